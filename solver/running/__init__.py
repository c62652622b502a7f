"""Running: a case from config to run folder (``runner``), case grids (``grid``), run-folder output
(``output``, ``vtk``), the throughput benchmark (``bench``) and how much Warp logs (``warp_log``); the ``owsc``
command is ``solver.cli``.

The top layer: may import everything below it (scene, cases, core, flume, bodies); nothing under
``solver/`` but ``solver.cli`` imports it.
"""
