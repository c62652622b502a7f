"""The wave flume: wave theory, wavemaker signals, flume sizing (length, dp, paddle, damping zone, gauge
positions), wave gauges on a running simulator and the analysis of gauge records.

Numpy only, apart from the gauges' call into the simulator they are handed. It may import
``solver.config`` and ``solver.errors``; it knows nothing of the flaps (``solver.bodies``) or of the
scene that puts them in the flume (``solver.scene``), and nothing of the core beyond that call.
"""
