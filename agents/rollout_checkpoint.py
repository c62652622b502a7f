"""The checkpoint of one batched episode (agents.rollout.run_batch): the tanks' whole state and the
records so far, in one .npz, so a batch killed part-way resumes at the control interval it had reached
and ends with the same records as an uninterrupted one (bit for bit on the CPU).

Written every ``every_s`` of wall time and, when ``stop`` (solver.running.runner.StopSignals) has
caught SIGTERM or SIGINT, at the end of the interval then running, after which RunStopped is raised. The
file is written whole under a temporary name and renamed (solver.running.output.write_npz): a kill
while writing leaves the previous checkpoint. It holds:

- ``sim.*`` and ``tanks.*``: owsc_env.tanks.TankBatch.state_dict (the Simulator's State and Control and
  each tank's clock, steps, action, observation and failure);
- ``rec.*``: the episode's records up to the last interval (agents.rollout.Records);
- ``meta_json``: the batch's ``key`` and the device kind (cpu or cuda; a checkpoint of another batch or
  device is not used, nor one that does not fit the env's scene), the intervals done, the env's random
  generator (its autoreset draws), and the wall time spent on the batch so far (s; the time after the
  last checkpoint of a killed process is lost to it).

Only policies without a ``reset`` (ConstantDamping, SB3Policy; TankGroups of them) can be checkpointed:
a policy's own state is not saved.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

META = "meta_json"


def saved_key(path) -> str | None:
    """The key of the checkpoint at ``path``; None where it cannot be read."""
    try:
        with np.load(path) as f:
            return json.loads(bytes(f[META]).decode()).get("key")
    except (OSError, ValueError, KeyError):
        return None


def _device_kind(venv) -> str:
    return "cuda" if venv.unwrapped.tanks.sim.model.device.is_cuda else "cpu"


class RolloutCheckpoint:
    """Saves and restores one batched episode at ``path``; ``key`` names the batch (e.g. its case names)."""

    def __init__(self, path, key: str, every_s: float = 120.0, stop=None, resume_hint: str | None = None):
        if not (np.isfinite(every_s) and every_s >= 0):
            raise ValueError(f"every_s must be finite and >= 0 s, got {every_s!r}")
        self.path, self.key, self.every_s, self.stop = Path(path), str(key), float(every_s), stop
        self.resume_hint = resume_hint
        self.wall_before_s = 0.0  # wall time the batch took in earlier processes, s
        self._started = self._last_save = time.perf_counter()

    def wall_time_s(self) -> float:
        """Wall time spent on the batch, this process's and earlier ones' (s)."""
        return self.wall_before_s + time.perf_counter() - self._started

    def load(self, venv):
        """Restores the saved episode into ``venv`` (its tanks and random generator) and returns its
        records (agents.rollout.Records); None where no checkpoint of this key exists."""
        from .rollout import Records

        if not self.path.is_file():
            return None
        with np.load(self.path) as f:
            meta = json.loads(bytes(f[META]).decode())
            if meta.get("key") != self.key:
                return None
            arrays = {k: f[k] for k in f.files if k != META}
        u = venv.unwrapped
        if meta.get("device") != _device_kind(venv):
            print(f"warning: {self.path} was written on {meta.get('device')}, this batch runs on {_device_kind(venv)}: "
                  "starting the batch afresh", file=sys.stderr)
            return None
        try:
            u.tanks.load_state_dict({k: v for k, v in arrays.items() if k.startswith(("sim.", "tanks."))})
        except ValueError as e:  # another scene (a config file edited since): the reset then overwrites every tank
            print(f"warning: {self.path} does not fit this batch ({e}): starting the batch afresh", file=sys.stderr)
            return None
        u.np_random.bit_generator.state = meta["rng"]
        self.wall_before_s = float(meta["wall_time_s"])
        print(f"resuming the batch from {self.path} after {meta['intervals_done']} of {u.tanks.max_steps} control "
              "intervals", file=sys.stderr)
        return Records.from_arrays({k[4:]: v for k, v in arrays.items() if k.startswith("rec.")})

    def save(self, venv, records) -> None:
        from solver.running import output

        u = venv.unwrapped
        arrays = u.tanks.state_dict()
        arrays.update({f"rec.{k}": v for k, v in records.to_arrays().items()})
        meta = {"key": self.key, "device": _device_kind(venv), "intervals_done": records.steps, "rng": u.np_random.bit_generator.state,
                "wall_time_s": self.wall_time_s()}
        arrays[META] = np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)
        output.write_npz(self.path, **arrays)
        self._last_save = time.perf_counter()

    def after_step(self, venv, records, last: bool) -> None:
        """Saves when due or asked to stop (then raises solver.errors.RunStopped); never after the last
        interval, whose records the caller is about to keep."""
        from solver.errors import RunStopped

        if last:
            return
        stopping = self.stop is not None and self.stop.received is not None
        if stopping or time.perf_counter() - self._last_save >= self.every_s:
            self.save(venv, records)
        if stopping:
            t = float(venv.unwrapped.tanks.sim.tank_times_s().max())
            raise RunStopped(self.path, t, self.stop.received, self.resume_hint)

    def remove(self) -> None:
        self.path.unlink(missing_ok=True)
