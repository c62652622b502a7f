"""One batched episode of an OWSCVectorEnv from chosen warm-start phases: tanks that start from the same
phase and differ only in their controller see the same waves (agents.search, agents.compare).

The episode runs through ``venv.step`` (the path an agent takes); the angle and rate recorded are the
observation's, in rad and rad/s (owsc_env.observation's scales). With a checkpoint
(agents.rollout_checkpoint) a killed episode resumes where it was.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class BatchEpisode:
    """Time series of one batched episode; arrays indexed [sample, tank, flap], sample 0 = the warm start."""

    t_s: np.ndarray  # (samples,) time since the warm start
    energy_j: np.ndarray  # energy absorbed since the start, J/m
    damping: np.ndarray  # damping in force over the interval ending at each sample (sample 0: the start's)
    angle_rad: np.ndarray
    rate_rad_s: np.ndarray
    diverged: np.ndarray  # (tanks,) bool
    divergence: list[str]
    excluded_particles: np.ndarray | None = None  # (tanks,) at the episode's end or the tank's divergence; -1 unknown
    solver_steps: np.ndarray | None = None  # (tanks,) time steps from still water (Records.solver_steps); None unknown


def reset_to_phases(venv, phases) -> np.ndarray:
    """Restores warm-start phase ``phases[i]`` into tank i of ``venv``; their observations (tanks, size)."""
    obs, _ = venv.reset(options={"warm_phase": np.asarray(phases, int)})
    return obs


def per_tank(infos: dict, key: str, n: int) -> np.ndarray:
    """``infos[key]`` per tank, taken from ``final_info`` for the tanks whose episode just ended."""
    values = np.array(infos[key], copy=True) if key in infos else None
    final = infos.get("_final_info", np.zeros(n, bool))
    if final.any():
        fin = infos["final_info"]
        if values is None:
            values = np.array(fin[key], copy=True)
        values[final] = fin[key][final]
    return values


@dataclass
class Records:
    """A batched episode so far: one entry per sample (sample 0 = the warm start), each (tanks, flaps)."""

    energy_j: list
    damping: list
    angle_rad: list
    rate_rad_s: list
    diverged: np.ndarray  # (tanks,) bool
    divergence: list[str]
    # (tanks,) time steps each tank took from still water: its warm start's, then each interval's until it
    # diverged (the env's solver_steps); None from a checkpoint written before it was recorded
    solver_steps: np.ndarray | None = None

    @property
    def steps(self) -> int:
        """Control intervals recorded."""
        return len(self.energy_j) - 1

    def to_arrays(self) -> dict[str, np.ndarray]:
        keys = ("energy_j", "damping", "angle_rad", "rate_rad_s")
        steps = {} if self.solver_steps is None else {"solver_steps": self.solver_steps.copy()}
        return {**{k: np.array(getattr(self, k)) for k in keys}, "diverged": self.diverged.copy(),
                "divergence": np.array(self.divergence, dtype=str), **steps}

    @classmethod
    def from_arrays(cls, a: dict) -> "Records":
        steps = np.array(a["solver_steps"], np.int64) if "solver_steps" in a else None
        return cls(list(a["energy_j"]), list(a["damping"]), list(a["angle_rad"]), list(a["rate_rad_s"]),
                   np.array(a["diverged"], bool), [str(t) for t in a["divergence"]], steps)


def stateless(policy) -> bool:
    """Whether ``policy`` keeps no state between calls (what a checkpoint can resume): one without
    ``reset``, or TankGroups of such."""
    from .policies import TankGroups

    if isinstance(policy, TankGroups):
        return all(stateless(p) for p, _ in policy.groups)
    return not hasattr(policy, "reset")


def run_batch(venv, policy, phases, checkpoint=None) -> BatchEpisode:
    """Tank i from warm phase ``phases[i]`` for one episode, actions from ``policy(obs (tanks, size))``.

    A tank that diverges is autoreset by the env and goes on from another start: from then on its
    energy stays where it was and it is flagged in ``diverged``.

    ``checkpoint`` (agents.rollout_checkpoint.RolloutCheckpoint): the episode resumes from it where it
    holds this batch, and is saved to it as it goes (``policy`` must then be stateless)."""
    tanks = venv.unwrapped.tanks
    lay, n = tanks.obs_layout, venv.num_envs
    names = lay.names
    ia = [names.index(f"angle_{f}") for f in range(lay.n_flaps)]
    ir = [names.index(f"rate_{f}") for f in range(lay.n_flaps)]
    if checkpoint is not None and not stateless(policy):
        raise ValueError("a checkpointed episode needs a stateless policy (one without reset())")
    rec = checkpoint.load(venv) if checkpoint is not None else None
    if rec is not None:
        obs = tanks.obs.copy()  # the observations the saved interval ended on
    else:
        obs = reset_to_phases(venv, phases)
        if hasattr(policy, "reset"):
            policy.reset()
        damping = tanks.damping_map.to_damping(obs[:, [names.index(f"damping_action_{f}") for f in range(lay.n_flaps)]])
        rec = Records([np.zeros((n, lay.n_flaps))], [damping], [obs[:, ia] * lay.angle_scale_rad],
                      [obs[:, ir] * lay.rate_scale_rad_s], np.zeros(n, bool), [""] * n,
                      tanks.sim.tank_steps())  # the warm start's steps, restored with its snapshot
    excluded = np.full(n, -1)  # -1: not seen (a tank that diverged before a resumed checkpoint)
    for k in range(rec.steps, tanks.max_steps):
        obs, _, _, truncated, infos = venv.step(policy(obs))
        # A tank's count at its episode's end, or at its divergence (it goes on from a reset after that).
        excluded = np.where(rec.diverged, excluded, per_tank(infos, "excluded_particles", n))
        seen = obs.copy()
        if truncated.any():
            seen[truncated] = np.stack([infos["final_obs"][i] for i in np.nonzero(truncated)[0]])
        de = np.where(rec.diverged[:, None], 0.0, per_tank(infos, "energy_j", n))
        if rec.solver_steps is not None:
            rec.solver_steps = rec.solver_steps + np.where(rec.diverged, 0, per_tank(infos, "solver_steps", n))
        newly = per_tank(infos, "diverged", n) & ~rec.diverged
        for i in np.nonzero(newly)[0]:
            rec.divergence[i] = str(infos["final_info"]["divergence"][i])
        rec.diverged |= newly
        rec.energy_j.append(rec.energy_j[-1] + de)
        rec.damping.append(per_tank(infos, "damping", n))
        rec.angle_rad.append(seen[:, ia] * lay.angle_scale_rad)
        rec.rate_rad_s.append(seen[:, ir] * lay.rate_scale_rad_s)
        if checkpoint is not None:
            checkpoint.after_step(venv, rec, last=k + 1 == tanks.max_steps)
    t = np.arange(tanks.max_steps + 1) * tanks.control_interval_s  # the solver lands on each interval's end
    return BatchEpisode(t, np.array(rec.energy_j), np.array(rec.damping), np.array(rec.angle_rad),
                        np.array(rec.rate_rad_s), rec.diverged, rec.divergence, excluded, rec.solver_steps)


def window_power(ep: BatchEpisode, period_s: float) -> tuple[np.ndarray, list[float]]:
    """Mean power per tank and flap (W/m) over the whole wave periods that end the episode (as
    ``owsc evaluate``), or over the whole episode where it is shorter than one period; and that window (s)."""
    from .evaluate import period_window_power

    samples, n, flaps = ep.energy_j.shape
    energy = ep.energy_j.reshape(samples, n * flaps)
    power, window = period_window_power(ep.t_s, energy, period_s)
    if not window:
        power, window = energy[-1] / ep.t_s[-1], [0.0, float(ep.t_s[-1])]
    return power.reshape(n, flaps), window
