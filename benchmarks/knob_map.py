"""The speed-accuracy-stability map over the solver's knobs for the WC4 flap case or the dam break.

A thin script over ``solver.studies.knob_map`` (run ``python benchmarks/knob_map.py --help``).
"""

import sys

from solver.studies.knob_map import main

if __name__ == "__main__":
    sys.exit(main())
