"""Running: a case from config to run folder (``runner``), case grids (``grid``), run-folder output
(``output``, ``vtk``) and the throughput benchmark (``bench``); the ``owsc`` command is ``solver.cli``.

The top layer: may import everything below it (scene, cases, core, flume, bodies); nothing under
``solver/`` but ``solver.cli`` imports it.
"""
