"""Studies: series of runs and the tables made from their folders (speed-accuracy and flap convergence
series with Richardson extrapolation, per-period tables), what the ``benchmarks/`` scripts run.

The layer above ``solver.running``: may import it and everything below; nothing under ``solver/``
imports it.
"""
