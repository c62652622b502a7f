"""Errors the solver raises: bad configuration and diverged simulations."""

from __future__ import annotations


class ConfigError(ValueError):
    """A configuration value is invalid; ``field`` is its dotted path (e.g. ``sph.dp``)."""

    def __init__(self, field: str, message: str):
        self.field, self.message = field, message
        super().__init__(f"config field '{field}': {message}")


class SimulationDiverged(RuntimeError):
    """The simulation left its sane range; says what, where (particle, position) and when."""

    def __init__(self, reason: str, time_s: float, step: int, particle: int = -1,
                 position_m: tuple[float, float] | None = None, value: float | None = None, tank: int = -1):
        self.reason = reason
        self.time_s = time_s
        self.step = step
        self.particle = particle
        self.position_m = position_m
        self.value = value
        self.tank = tank
        where = ""
        if particle >= 0:
            where = f" at particle {particle}"
            if tank >= 0:
                where += f" of tank {tank}"
            if position_m is not None:
                where += f" (x={position_m[0]:.6g} m, z={position_m[1]:.6g} m)"
        val = f", value {value:.6g}" if value is not None else ""
        super().__init__(f"simulation diverged: {reason}{where}{val}, t={time_s:.6g} s, step {step}")

    def to_dict(self) -> dict:
        return {"reason": self.reason, "time_s": self.time_s, "step": self.step, "particle": self.particle,
                "position_m": list(self.position_m) if self.position_m else None, "value": self.value,
                "tank": self.tank, "message": str(self)}


class RunStopped(RuntimeError):
    """A run was asked to stop (SIGTERM or SIGINT) and left a checkpoint at ``time_s``; resuming
    continues it with nothing lost or repeated."""

    def __init__(self, out_dir, time_s: float, signal_name: str, resume: str | None = None):
        self.out_dir = out_dir
        self.time_s = time_s
        self.signal_name = signal_name
        resume = resume or f"owsc run --resume {out_dir}"
        super().__init__(f"run stopped by {signal_name} at t={time_s:.6g} s; checkpoint written to {out_dir} "
                         f"(resume: {resume})")

    @property
    def exit_code(self) -> int:
        """128 + the signal's number, as a shell reports a process ended by that signal."""
        import signal

        return 128 + signal.Signals[self.signal_name].value
