"""OWSCEnv: one SPH wave tank with hinged flaps whose PTO damping an agent sets (Gymnasium API)."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .action import check_action
from .render import rasterise
from .tanks import TankBatch


class OWSCEnv(gym.Env):
    """
    ## Description

    A 2D SPH numerical wave tank (solver/, NVIDIA Warp): a flap paddle at the left end makes regular
    (or JONSWAP) waves that run past one or more hinged oscillating wave surge converter (OWSC) flaps
    to a damping zone at the right end. Each flap turns about its hinge under the fluid torque,
    gravity and a linear power take-off (PTO) torque -nu * Omega. The agent sets the PTO damping nu
    of every flap once per control interval and is paid the energy the PTOs absorb. A fixed linear
    PTO, the paper's case, is the policy that always returns the same action.

    The scene is any flap config (``case: waves``, ``flaps.count >= 1``), e.g. ``configs/paper/wc4.yaml``
    with ``overrides=["flaps.count=1"]`` (the paper configs set no flaps themselves) or the tiny CPU
    scene ``configs/tiny/single_flap.yaml``, with ``--set``-style overrides.

    ## Action Space

    ``Box(-1, 1, (flaps,), float32)``: one value per flap, mapped to the damping nu in
    [nu_min, nu_max] N m s/rad per m of flap width, held over the control interval:

    - ``damping_map="log"`` (default): log nu linear in the action, a = -1 -> nu_min, 0 -> sqrt(nu_min nu_max),
      1 -> nu_max;
    - ``damping_map="linear"``: nu linear in the action.

    Finite actions outside [-1, 1] are clipped to it; NaN or inf raise ValueError (naming the action),
    as does a wrong shape (naming the expected shape). ``owsc_env.PhysicalDamping`` wraps the env to
    take nu itself. The damping in force is in ``info["damping"]``.

    ## Observation Space

    ``Box(-10, 10, (size,), float32)``, every entry dimensionless and clipped to [-10, 10]; in order
    (names in ``env.unwrapped.observation_names``):

    | entries | observation | scale |
    |---|---|---|
    | flaps | flap angle from the vertical (rad, positive towards the beach) | angle_scale_rad (0.5 rad) |
    | flaps | flap angular rate (rad/s) | angle_scale_rad * omega, omega = 2 pi / T |
    | gauges | surface elevation at the 3 gauges up-wave of the first flap (the scene's reflection array, x ascending), read from the water volume in the gauge column | H / 2 |
    | flaps | damping in force, as its action value in [-1, 1] | - |
    | 2 (``wave_phase_obs=True``) | sin, cos of the paddle's phase omega t + phi_0 | - |

    ## Rewards

    The energy the PTOs absorbed during the control interval, summed over the flaps, over the energy
    the incident wave brings to a 1 m wide flap in that time: reward = sum_f dE_f / (P_inc dt), with
    dE_f from the solver's float64 absorbed-energy counter (nu Omega^2 summed over every solver
    step), P_inc = ``scene.energy_flux_w_m`` (target wave height, eq. 17 of the paper; a JONSWAP
    sea: the sum over its components, about rho g Hm0^2 c_g / 16) and dt the
    control interval. A step's reward is the capture factor of that interval; an episode's mean
    reward is the episode's capture factor. ``info`` has per flap ``power_w`` (W/m, mean over the
    interval) and ``energy_j`` (J/m), and ``incident_flux_w_m``.

    ## Starting State

    The waves after their transient: once per scene, the tank is simulated from still water through
    the paddle's ramp, the waves' travel to the last flap at the group velocity and 2 wave periods
    (``warmup_s``, the rule that starts the power window of ``owsc run``), and then over one more
    period, saving the tank at ``warm_phases`` evenly spaced instants. ``reset`` restores one of
    them, chosen with ``self.np_random`` (or given: ``reset(options={"warm_phase": k})``). The warm-up runs at the config's ``pto.damping``, which is
    therefore the damping in force at the start. The snapshots are cached in memory and on disk
    (``cache_dir``, one npz per scene keyed by a hash of the resolved config, the device kind, the
    number of phases and the warm-up time), so a scene is warmed up once per machine.

    ## Episode End

    There is no terminal state (``terminated`` is always False). The episode is truncated after
    ``ceil(episode_s / control_interval_s)`` steps, or at once if the simulation diverges: then the
    reward is 0.0, the observation is the last finite one, ``info["diverged"]`` is True and
    ``info["divergence"]`` says what failed, where and when. Nothing non-finite reaches the caller.
    With ``checks.max_excluded_fraction`` > 0 (configs/paper) a particle that leaves its density band or
    rises above the walls is excluded instead, up to that fraction of the tank's fluid;
    ``info["excluded_particles"]`` counts them (0 with exclusion off).

    The clean window (``env.unwrapped.clean_window_s``) is the time after the warm start until the
    waves reflected by the first flap, reflected again by the paddle (which absorbs nothing), are
    back at the flap: 3 x_f / c_g - warmup_s, x_f the first flap's distance from the paddle. An
    ``episode_s`` beyond it warns (once per scene). In the paper's sized tanks (flap 2 L from the
    paddle) it is 1.5-1.8 s (WC1, WC4, WC6 with one flap), in the tiny scene 0: a longer one needs a
    longer paddle-to-flap distance (``waves.structure_distance_wavelengths``).

    ## Arguments

    ```python
    import gymnasium as gym
    import owsc_env

    env = gym.make("owsc_env/OWSC-v0", config="configs/paper/wc4.yaml", overrides=["flaps.count=1", "pto.damping=20"],
                   control_interval_s=0.1, episode_s=20.0, device="cuda")
    ```

    - ``config`` (path): a flap scene; ``overrides``: list of ``"dotted.key=value"`` (unknown keys raise
      ``solver.ConfigError``); ``run.tanks`` is set by the env.
    - ``control_interval_s`` (0.1 s): time between actions; the solver lands on it exactly.
    - ``episode_s`` (20 s): episode length in simulated time, >= control_interval_s.
    - ``nu_min``, ``nu_max`` (1, 100 N m s/rad per m): the damping range, set for the paper's scale
      (its runs use 10-100); scale it to the scene (the tiny scene's flap wants about 0.1-10).
    - ``damping_map`` ("log"): "log" or "linear".
    - ``warm_phases`` (8): number of start phases over one wave period.
    - ``warmup_s`` (None): warm-up time (s); None = the rule above.
    - ``cache_dir`` (None): warm-start cache folder; None = ``$OWSC_CACHE`` or ``~/.cache/owsc_env``.
    - ``wave_phase_obs`` (False): add the paddle phase to the observation (regular waves only).
    - ``angle_scale_rad`` (0.5 rad): scale of the angle and rate observations.
    - ``device`` (None): Warp device, "cpu" or "cuda"; None = CUDA when present.
    - ``render_mode``: None or "rgb_array" (the tank, particles coloured by speed, flaps and gauges marked).

    ## Version History

    - v0: first version (issue 19).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, config, overrides=(), control_interval_s: float = 0.1, episode_s: float = 20.0,
                 nu_min: float = 1.0, nu_max: float = 100.0, damping_map: str = "log", warm_phases: int = 8,
                 warmup_s: float | None = None, cache_dir=None, wave_phase_obs: bool = False,
                 angle_scale_rad: float = 0.5, device: str | None = None, render_mode: str | None = None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        self.render_mode = render_mode
        self.tanks = TankBatch(config, overrides, tanks=1, control_interval_s=control_interval_s, episode_s=episode_s,
                               device=device, nu_min=nu_min, nu_max=nu_max, damping_map=damping_map,
                               warm_phases=warm_phases, warmup_s=warmup_s, cache_dir=cache_dir,
                               wave_phase_obs=wave_phase_obs, angle_scale_rad=angle_scale_rad)
        self.sim = self.tanks.sim
        self.damping_map = self.tanks.damping_map
        self.clean_window_s = self.tanks.clean_window_s
        self.observation_names = self.tanks.obs_layout.names
        self.action_space = spaces.Box(-1.0, 1.0, (self.tanks.n_flaps,), np.float32)
        self.observation_space = self.tanks.obs_layout.space
        self.metadata = {**self.metadata, "render_fps": max(1, round(1 / self.tanks.control_interval_s))}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        phase = int(self.np_random.integers(len(self.tanks.warm.times_s)))
        if options and "warm_phase" in options:  # a chosen start instead of a drawn one
            phase = int(self.tanks.chosen_phases(options["warm_phase"], 1)[0])
        info = self.tanks.reset_tanks([0], [phase])[0]
        return self.tanks.obs[0].copy(), info

    def step(self, action):
        a = check_action(action, self.action_space.shape)  # the single env's shape, not the batch's
        obs, reward, truncated, infos = self.tanks.step(a[None, :])
        return obs[0], float(reward[0]), False, bool(truncated[0]), infos[0]

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        p = self.sim.particles()
        lay, sc = self.sim.model.layout, self.tanks.scene
        box = (lay.grid_lo[0], lay.grid_lo[1], lay.grid_hi[0], lay.grid_hi[1])
        frame, _ = rasterise(p["pos"], p["vel"], p["kind"], box, sc.dp_m,
                             math.pi * sc.height_m / sc.period_s,  # deep-water orbital speed at the crest
                             [self.sim.config.tank.x0_m + x for x in self.tanks.gauges_x_m])
        return frame
