"""Power and angle amplitude of flap runs, wave period by wave period, as a Markdown table.

A thin script over ``solver.studies.period_table`` (run ``python benchmarks/period_table.py --help``).
"""

import sys

from solver.studies.period_table import main

if __name__ == "__main__":
    sys.exit(main())
