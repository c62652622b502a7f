"""Convergence and its price for one flap case: P_e and the angle amplitude against wall time.

A thin script over ``solver.studies.flap_convergence`` (run ``python benchmarks/flap_convergence.py --help``).
"""

import sys

from solver.studies.flap_convergence import main

if __name__ == "__main__":
    sys.exit(main())
