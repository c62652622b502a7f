"""Speed against accuracy for one wave condition: a resolution series in the sized and the full tank.

A thin script over ``solver.studies.speed_accuracy`` (run ``python benchmarks/speed_accuracy.py --help``).
"""

import sys

from solver.studies.speed_accuracy import main

if __name__ == "__main__":
    sys.exit(main())
