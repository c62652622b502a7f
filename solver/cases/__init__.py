"""Cases: what each kind of run samples over time and puts in its summary.

A case is built from the simulator's scene, samples the running simulator (``sample``) and writes
its summary at the end; the analysis of the records it keeps lives with the physics it measures
(``solver.flume.analysis``, ``solver.bodies.flap_power``, ``solver.bodies.flap_theory``). Cases may
import the flume, the bodies and the core's read-back API; the running layer (``solver.running``)
imports them, nothing below does.
"""

from .free_decay import FreeDecay
from .standing_wave import StandingWave
from .validation import DamBreak, Hydrostatic
from .waves import Waves

CASES = {"hydrostatic": Hydrostatic, "dam_break": DamBreak, "waves": Waves, "free_decay": FreeDecay,
         "standing_wave": StandingWave}
