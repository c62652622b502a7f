"""Bodies in the flume: the flaps' shapes, mass properties and particle outlines (``flaps``), their linear
theory (hydrostatics, radiation, free decay, response to a wave, chatter number: ``flap_theory``) and
the analysis of flap records (PTO power over whole periods, first swing: ``flap_power``).

The hinge equation itself is one phase of the core's step (``solver.core.kernels.bodies``). May
import ``solver.config``, ``solver.errors``, the core's constants and the flume (wave theory and
record analysis); the flume never imports it.
"""
