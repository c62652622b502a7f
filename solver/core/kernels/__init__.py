"""The Warp kernels of the core, one module per concern: shared formulas and the constants bundle (common),
cell-list neighbour search (neighbours), particle interactions (interactions), time integration and
checks (integrate), the hinge equation of motion (bodies), gauge sampling (gauges) and per-tank
bookkeeping (tanks). They import ``solver.core.constants`` and each other only.
"""
