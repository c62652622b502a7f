"""The engine under OWSCEnv and OWSCVectorEnv: N tanks of one flap scene in one Simulator, stepped one
control interval at a time, with action -> damping, observation, reward and reset from warm starts.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import warp as wp

from solver import load_config
from solver.core.simulator import PTO_DAMPING_MAX, Simulator
from solver.scene.build import build_scene
from solver.flume.gauges import WaveGauges
from solver.running.output import default_cache_dir

from . import warm_start
from .action import DampingMap, check_action
from .observation import ObservationLayout

_WARNED: set[tuple[str, float]] = set()  # (scene key, episode_s): warn about the clean window once


def load_flap_config(config, overrides, tanks: int):
    """The config file with overrides and ``run.tanks``; ValueError naming ``config`` without flaps."""
    cfg = load_config(config, list(overrides or []) + [f"run.tanks={tanks}"])
    if cfg.case != "waves" or cfg.flaps.count < 1:
        raise ValueError(f"config {str(config)!r} must be a wave scene with flaps (case: waves, flaps.count >= 1), "
                         f"got case {cfg.case!r} with {cfg.flaps.count} flaps")
    return cfg


def as_number(name: str, value) -> float:
    """``value`` as a float; ValueError naming ``name`` where it is no number (a string, None, a bool)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a number, got {value!r}")
    return float(value)


def _positive(name: str, value) -> float:
    v = as_number(name, value)
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"{name} must be finite and > 0 s, got {value!r}")
    return v


def check_arguments(*, control_interval_s=0.1, episode_s=20.0, nu_min=1.0, nu_max=100.0, damping_map="log",
                    warm_phases=8, warmup_s=None, angle_scale_rad=0.5, overrides=()) -> dict:
    """The env's arguments checked as the env checks them, without building anything (a ValueError naming the
    first bad one; agent configs are checked with it too), and converted: the times and scales as floats, the
    damping map a DampingMap, warm_phases an int, overrides a tuple (warmup_s None: the scene's own)."""
    out = {"control_interval_s": _positive("control_interval_s", control_interval_s),
           "episode_s": _positive("episode_s", episode_s)}
    if out["control_interval_s"] > out["episode_s"] * (1 + 1e-12):
        raise ValueError(f"control_interval_s ({control_interval_s} s) must not exceed episode_s ({episode_s} s)")
    phases = as_number("warm_phases", warm_phases)
    if not math.isfinite(phases) or int(phases) != phases or phases < 1:
        raise ValueError(f"warm_phases must be an integer >= 1, got {warm_phases!r}")
    overrides = () if overrides is None else overrides
    if not isinstance(overrides, (list, tuple)) or not all(isinstance(o, str) for o in overrides):
        raise ValueError(f"overrides must be a list of 'KEY=VALUE' strings, got {overrides!r}")
    out["damping_map"] = DampingMap(as_number("nu_min", nu_min), as_number("nu_max", nu_max), damping_map)
    if out["damping_map"].nu_max > PTO_DAMPING_MAX:
        raise ValueError(f"nu_max must not exceed the solver's {PTO_DAMPING_MAX:g} N m s/rad per m, got {nu_max!r}")
    warmup = None if warmup_s is None else _positive("warmup_s", warmup_s)
    angle = as_number("angle_scale_rad", angle_scale_rad)
    if not (math.isfinite(angle) and angle > 0):
        raise ValueError(f"angle_scale_rad must be finite and > 0 rad, got {angle_scale_rad!r}")
    return {**out, "warm_phases": int(phases), "overrides": tuple(overrides), "angle_scale_rad": angle,
            "warmup_s": warmup}


class TankBatch:
    """``tanks`` tanks of the flap scene ``config``; see OWSCEnv for the meaning of the arguments."""

    def __init__(self, config, overrides=(), *, tanks: int = 1, control_interval_s: float = 0.1,
                 episode_s: float = 20.0, device: str | None = None, nu_min: float = 1.0, nu_max: float = 100.0,
                 damping_map: str = "log", warm_phases: int = 8, warmup_s: float | None = None,
                 cache_dir: str | Path | None = None, wave_phase_obs: bool = False, angle_scale_rad: float = 0.5):
        a = check_arguments(control_interval_s=control_interval_s, episode_s=episode_s, nu_min=nu_min, nu_max=nu_max,
                            damping_map=damping_map, warm_phases=warm_phases, warmup_s=warmup_s,
                            angle_scale_rad=angle_scale_rad, overrides=overrides)
        self.control_interval_s, self.episode_s, self.damping_map = a["control_interval_s"], a["episode_s"], a["damping_map"]
        overrides, warm_phases, angle_scale_rad, warmup_s = a["overrides"], a["warm_phases"], a["angle_scale_rad"], a["warmup_s"]
        # Whole control intervals; a remainder of episode_s adds one more interval.
        self.max_steps = math.ceil(self.episode_s / self.control_interval_s - 1e-9)

        cfg = load_flap_config(config, overrides, tanks)
        dev = wp.get_device(device)
        self.sim = Simulator(build_scene(cfg), device=str(dev))
        self.scene = scene = self.sim.scene.wave
        if wave_phase_obs and cfg.waves.kind != "regular":
            raise ValueError(f"wave_phase_obs needs regular waves, the config has waves.kind={cfg.waves.kind!r}")
        self.n_tanks, self.n_flaps = cfg.run.tanks, self.sim.n_flaps
        x0 = cfg.tank.x0_m
        # The gauges of the scene that stand up-wave of the first flap (its 3-gauge reflection array).
        self.gauges_x_m = sorted(x for x in scene.gauges_x_m if x < min(scene.flaps_x_m))[:3]
        self.gauges = WaveGauges(self.sim, [x0 + x for x in self.gauges_x_m])  # still water at t = 0
        self.obs_layout = ObservationLayout(self.n_flaps, len(self.gauges_x_m), scene.period_s, scene.height_m,
                                            angle_scale_rad, bool(wave_phase_obs))
        self.flux_w_m = scene.energy_flux_w_m
        self.warmup_s = warm_start.warmup_time_s(scene) if warmup_s is None else warmup_s
        self.clean_window_s = warm_start.clean_window_s(scene, self.warmup_s)

        def one_tank_simulator():
            if self.n_tanks == 1:
                return self.sim  # still at t = 0: warm it up here rather than build a second one
            return Simulator(build_scene(load_flap_config(config, overrides, 1)), device=str(dev))

        cache = Path(cache_dir) if cache_dir is not None else default_cache_dir()
        self.warm = warm_start.load_or_make(self.sim.config, "cuda" if dev.is_cuda else "cpu", int(warm_phases),
                                            self.warmup_s, cache, one_tank_simulator)
        self._snapshots = [self.sim.tank_snapshot_from_numpy(s) for s in self.warm.snapshots]  # on the device
        if self.episode_s > self.clean_window_s and (self.warm.key, self.episode_s) not in _WARNED:
            _WARNED.add((self.warm.key, self.episode_s))
            warnings.warn(f"episode_s = {self.episode_s:g} s exceeds the clean window of {self.clean_window_s:.3g} s: "
                          "waves reflected by the flap and again by the paddle reach the flap during the episode",
                          stacklevel=3)

        n = self.n_tanks
        self.start_time_s = np.zeros(n)
        self.steps_done = np.zeros(n, int)
        self.action = np.zeros((n, self.n_flaps))
        self.obs = np.zeros((n, self.obs_layout.size), np.float32)
        self.failed = np.zeros(n, bool)
        self.failure_text = [""] * n

    # ------------------------------------------------------------------ helpers
    def _observe(self, fs: dict, times_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Observations of every tank from its flap state and clock, and whether its raw readings are finite
        (checked before the observation's clip, which would turn an inf into a finite bound)."""
        eta = self.gauges.read()["volume_m"]
        phase = self.scene.paddle_omegas_rad_s[0] * times_s + self.scene.paddle_phases_rad[0]
        obs = self.obs_layout.build(fs["angle_rad"], fs["omega_rad_s"], eta, self.action, phase)
        finite = (np.all(np.isfinite(fs["angle_rad"]), axis=1) & np.all(np.isfinite(fs["omega_rad_s"]), axis=1)
                  & np.all(np.isfinite(eta), axis=1) & np.all(np.isfinite(obs), axis=1))
        return obs, finite

    def _remember(self, fs: dict, times_s: np.ndarray, tank_steps: np.ndarray) -> None:
        """What the next step starts from (the solver's values, read once per reset or step)."""
        self._energy_j, self._times_s, self._tank_steps = fs["energy_j"], times_s, tank_steps

    def episode_time_s(self) -> np.ndarray:
        """Time of each tank since its warm start (s)."""
        return self._times_s - self.start_time_s

    # ------------------------------------------------------------------ reset
    def chosen_phases(self, warm_phase, n: int) -> np.ndarray:
        """``warm_phase`` (one index, or one per tank) as n phase indices; ValueError naming it if out of range."""
        k = len(self.warm.times_s)
        try:
            phases = np.broadcast_to(np.asarray(warm_phase), (n,))
        except ValueError:
            raise ValueError(f"options['warm_phase'] must be one index or {n}, got {warm_phase!r}") from None
        if not np.issubdtype(phases.dtype, np.integer) or phases.min() < 0 or phases.max() >= k:
            raise ValueError(f"options['warm_phase'] must be integers in [0, {k - 1}], got {warm_phase!r}")
        return phases.astype(int)

    def reset_tanks(self, tanks, phases) -> list[dict]:
        """Restores warm-start phase ``phases[i]`` into tank ``tanks[i]``; their observations go to ``self.obs``."""
        tanks = np.asarray(tanks, int)
        for tank, k in zip(tanks, phases):
            self.sim.restore_tank(int(tank), self._snapshots[int(k)])
        fs = self.sim.flap_state()
        times = self.sim.tank_times_s()
        self._remember(fs, times, self.sim.tank_steps())
        self.start_time_s[tanks] = times[tanks]
        self.steps_done[tanks] = 0
        self.failed[tanks] = False
        for tank in tanks:
            self.failure_text[tank] = ""
        # The warm-up ran at the config's damping (pto.damping): that is the damping in force at the start.
        self.action[tanks] = self.damping_map.to_action(fs["pto_damping"][tanks])
        self.obs[tanks] = self._observe(fs, times)[0][tanks]
        return [{"time_s": float(times[t]), "warm_phase": int(k), "damping": fs["pto_damping"][t].copy()}
                for t, k in zip(tanks, phases)]

    # ------------------------------------------------------------------ save / restore
    _FIELDS = ("start_time_s", "steps_done", "action", "obs", "failed")  # besides failure_text

    def state_dict(self) -> dict[str, np.ndarray]:
        """Everything the next step starts from, as host arrays for ``np.savez``: the simulator's whole
        state (``sim.*``, Simulator.save_state) and the batch's own (``tanks.*``: each tank's start time,
        steps done, last action, observation and failure)."""
        d = {f"sim.{k}": v for k, v in self.sim.save_state().items()}
        d.update({f"tanks.{k}": getattr(self, k).copy() for k in self._FIELDS})
        d["tanks.failure_text"] = np.array(self.failure_text, dtype=str)
        return d

    def load_state_dict(self, d: dict) -> None:
        """Restores a :meth:`state_dict` of a batch of this scene and size (ValueError naming the entry
        otherwise); the next step continues as the saved batch's would have."""
        for k in self._FIELDS:
            value, mine = np.asarray(d[f"tanks.{k}"]), getattr(self, k)
            if value.shape != mine.shape:
                raise ValueError(f"batch state entry tanks.{k} has shape {value.shape}, this batch expects {mine.shape} "
                                 "(a state of another scene or tank count?)")
        self.sim.load_state({k[4:]: v for k, v in d.items() if k.startswith("sim.")})
        for k in self._FIELDS:
            getattr(self, k)[...] = d[f"tanks.{k}"]
        self.failure_text = [str(t) for t in d["tanks.failure_text"]]
        self._remember(self.sim.flap_state(), self.sim.tank_times_s(), self.sim.tank_steps())

    # ------------------------------------------------------------------ step
    def step(self, actions, name: str = "action"):
        """Advances every live tank by one control interval with ``actions`` (tanks, flaps).

        Returns obs (tanks, size) float32, reward (tanks,), truncated (tanks,) bool, one info dict per tank.
        """
        a = np.clip(check_action(actions, (self.n_tanks, self.n_flaps), name), -1.0, 1.0)
        nu = self.damping_map.to_damping(a)
        live = ~self.failed
        self.action[live] = a[live]
        self.sim.set_pto_damping(nu)
        e0, steps0 = self._energy_j, self._tank_steps
        ends = self.start_time_s + (self.steps_done + 1) * self.control_interval_s
        ends[~live] = self._times_s[~live]  # a failed tank waits for its reset
        failed = self.sim.advance_to(ends, raise_on_divergence=False)
        errors = self.sim.failures() if failed else {}
        failures = {w: errors[w] for w in failed if live[w]}  # a tank that failed earlier is frozen: not news
        fs, times, tank_steps = self.sim.flap_state(), self.sim.tank_times_s(), self.sim.tank_steps()
        obs, finite = self._observe(fs, times)
        energy = fs["energy_j"] - e0
        steps = tank_steps - steps0
        self._remember(fs, times, tank_steps)
        for tank, err in failures.items():
            self.failure_text[tank] = str(err)
        finite &= np.all(np.isfinite(energy), axis=1)
        for tank in np.nonzero(live & ~finite)[0]:
            if tank not in failures:
                self.failure_text[tank] = "non-finite observation or energy without a solver failure"
        newly = np.zeros(self.n_tanks, bool)
        newly[list(failures)] = True
        newly |= live & ~finite
        self.failed |= newly
        ok = live & ~newly
        # A failed tank shows its last finite observation and earns nothing.
        self.obs[ok] = obs[ok]
        energy[~ok] = 0.0
        reward = energy.sum(axis=1) / (self.flux_w_m * self.control_interval_s)
        self.steps_done[live] += 1
        truncated = (self.steps_done >= self.max_steps) | self.failed
        excluded = self.sim.excluded_particles()
        infos = [{"power_w": energy[t] / self.control_interval_s, "energy_j": energy[t].copy(),
                  "incident_flux_w_m": self.flux_w_m, "time_s": float(times[t]),
                  "episode_time_s": float(times[t] - self.start_time_s[t]), "damping": nu[t].copy(),
                  "solver_steps": int(steps[t]), "excluded_particles": int(excluded[t]),
                  "diverged": bool(self.failed[t]), "divergence": self.failure_text[t]}
                 for t in range(self.n_tanks)]
        return self.obs.copy(), reward, truncated, infos
