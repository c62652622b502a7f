"""The SPH core: Model / State / Control of a batch of tanks, the time step, the Simulator, the Warp kernels.

Owns the weakly-compressible SPH scheme (kernel, EOS, continuity, momentum, density diffusion,
shifting, symplectic and Verlet integration, DBC boundaries, hinged bodies' equation of motion),
each tank's device clock, the health checks and the read-back API. It is built from a layout
(``layout.TankLayout``) and a resolved config and knows nothing of waves or flap theory: it may
import ``solver.config``, ``solver.errors`` and itself only, never the flume, the bodies, the scene,
the cases or the running layer.
"""
