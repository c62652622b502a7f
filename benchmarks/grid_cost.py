"""What a case grid would cost on one GPU, projected from one measured case (particles and steps per batch).

A thin script over ``solver.studies.grid_cost`` (run ``python benchmarks/grid_cost.py --help``).
"""

import sys

from solver.studies.grid_cost import main

if __name__ == "__main__":
    sys.exit(main())
