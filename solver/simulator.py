"""Simulator: owns Model, State, Control and Workspace; advances to a time exactly; checks health.

Steps are launched in blocks of ``run.block_steps``; on CUDA a block is captured once as a graph
and replayed. After each block the host reads the clock and the failure record (one small copy),
so a diverging run stops within one block and raises :class:`SimulationDiverged`.
"""

from __future__ import annotations

import time

import numpy as np
import warp as wp

from .config import Config
from .errors import SimulationDiverged
from .kernels import bodies, common, integrate, interactions, neighbours
from .kernels.integrate import T, T_END
from .model import Control, Model, State, build
from .step import STEPPERS, Workspace

FAILURE_REASONS = {
    common.FAIL_NONFINITE: "non-finite position, velocity or density (NaN/inf)",
    common.FAIL_DENSITY: "fluid density outside the allowed band (checks.max_density_deviation)",
    common.FAIL_DOMAIN: "particle left the domain (above the walls or outside the cell grid)",
    common.FAIL_WALL: "fluid particle passed through a wall (checks.wall_tolerance_dp)",
    common.FAIL_DT: "time step collapsed below checks.min_dt_fraction of the acoustic step (or non-finite forces)",
}


@wp.kernel
def _set_clock_entry(clock: wp.array(dtype=wp.float64), index: int, value: wp.float64):
    clock[index] = value


class Simulator:
    """A batch of identical SPH tanks on one Warp device."""

    def __init__(self, cfg: Config, device: str | None = None, use_graphs: bool = True):
        wave_scene = None
        if cfg.case == "waves":
            from .wave_tank import resolve_wave_scene

            cfg, wave_scene = resolve_wave_scene(cfg)
        self.config = cfg
        self.model, self.state, self.control = build(cfg, device, wave_scene)
        self.ws = Workspace.create(self.model)
        self._stepper = STEPPERS[cfg.sph.integrator]
        self.block_steps = cfg.run.block_steps
        self.use_graphs = use_graphs and self.model.device.is_cuda
        self._graph = None
        self.compile_time_s = self._load_kernels()
        self.wall_time_s = 0.0  # time spent inside advance_to
        self._sort_in_place()

    def _sort_in_place(self):
        """Sorts State by cell (through the workspace buffer) so cell ranges match the State arrays."""
        from .step import sort_into

        a, b = self.state.particles, self.ws.alt
        sort_into(self.model, a, b, self.ws, self.state)
        a.assign_from(b)

    # ------------------------------------------------------------------ setup
    def _load_kernels(self) -> float:
        t0 = time.perf_counter()
        from .kernels import gauges

        for module in (neighbours, interactions, integrate, gauges, bodies):
            wp.load_module(module, device=self.model.device)
        wp.load_module(_set_clock_entry.module, device=self.model.device)
        return time.perf_counter() - t0

    @property
    def device_name(self) -> str:
        d = self.model.device
        return f"{d.alias} ({d.name})"

    # ------------------------------------------------------------------ stepping
    def _run_block(self):
        m, s, c, ws = self.model, self.state, self.control, self.ws
        if not self.use_graphs:
            for _ in range(self.block_steps):
                self._stepper(m, s, c, ws)
            return
        if self._graph is None:
            # Warm the sort's temporary allocations outside the capture, then capture one block.
            self._stepper(m, s, c, ws)
            try:
                with wp.ScopedCapture(device=m.device) as capture:
                    for _ in range(self.block_steps):
                        self._stepper(m, s, c, ws)
                self._graph = capture.graph
            except Exception:  # capture unsupported on this driver/config: stay eager
                self.use_graphs = False
                self._graph = None
            return
        wp.capture_launch(self._graph)

    def advance_to(self, t_end_s: float, on_block=None) -> None:
        """Steps every tank until the clock reads exactly ``t_end_s`` (s)."""
        wp.launch(_set_clock_entry, 1, inputs=[self.state.clock, T_END, wp.float64(t_end_s)], device=self.model.device)
        t0 = time.perf_counter()
        try:
            while True:
                self._run_block()
                clock = self.state.clock.numpy()
                self._raise_if_failed(clock)
                if on_block is not None:
                    on_block(float(clock[T]))
                if clock[T] >= t_end_s:
                    break
        finally:
            self.wall_time_s += time.perf_counter() - t0

    def advance_steps(self, n_steps: int) -> None:
        """Takes at least ``n_steps`` time steps (whole blocks) with no end time in sight (benchmarks)."""
        wp.launch(_set_clock_entry, 1, inputs=[self.state.clock, T_END, wp.float64(1.0e30)], device=self.model.device)
        target = self.steps + n_steps
        t0 = time.perf_counter()
        try:
            while self.steps < target:
                self._run_block()
                self._raise_if_failed()
        finally:
            self.wall_time_s += time.perf_counter() - t0

    def _raise_if_failed(self, clock=None):
        info = self.ws.fail_info.numpy()
        if info[0] == 0:
            return
        vals = self.ws.fail_vals.numpy()
        pid = int(info[2])
        npt = self.model.n_per_tank
        raise SimulationDiverged(
            reason=FAILURE_REASONS.get(int(info[1]), f"failure code {info[1]}"), time_s=float(vals[3]),
            step=self.steps, particle=pid % npt if pid >= 0 else -1, tank=pid // npt if pid >= 0 else -1,
            position_m=(float(vals[0]), float(vals[1])), value=float(vals[2]))

    # ------------------------------------------------------------------ read-back
    @property
    def time_s(self) -> float:
        return float(self.state.clock.numpy()[T])

    @property
    def steps(self) -> int:
        return int(self.state.steps.numpy()[0])

    def particles(self) -> dict[str, np.ndarray]:
        """Host copies in original particle order: pos (n,2) m, vel (n,2) m/s, rho, pressure, kind, tank."""
        a = self.state.particles
        pid = a.pid.numpy()
        out = {}
        for name in ("pos", "vel", "rho", "kind"):
            arr = getattr(a, name).numpy()
            res = np.empty_like(arr)
            res[pid] = arr
            out[name] = res
        p = self.model.params
        x = out["rho"].astype(np.float64) / p.rho0
        out["pressure"] = p.eos_b * (x**7 - 1.0)
        out["tank"] = self.model.world.numpy()
        return out

    def gauge_columns(self, gauges_x_m) -> tuple[np.ndarray, np.ndarray]:
        """Fluid colour function C = sum_j V_j W on vertical lines at each gauge x (m, absolute).

        Returns (z (nz,), C (tanks, gauges, nz)); z runs from 2h below the bed to 2h above the walls.
        """
        from .kernels.gauges import gauge_colour

        m = self.model
        key = tuple(gauges_x_m)
        if getattr(self, "_gauge_key", None) != key:
            two_h = 2.0 * m.h
            z = np.arange(-two_h, m.config.tank.height_m + two_h, 0.25 * m.dp)
            self._gauge_key = key
            self._gauge_z = z
            self._gauge_x = wp.array(np.asarray(gauges_x_m, np.float64), wp.float64, device=m.device)
            self._gauge_zs = wp.array(z, wp.float64, device=m.device)
            self._gauge_c = wp.zeros((m.n_tanks * len(gauges_x_m), len(z)), float, device=m.device)
        a, ws = self.state.particles, self.ws
        wp.launch(gauge_colour, self._gauge_c.shape,
                  inputs=[self._gauge_x, self._gauge_zs, len(gauges_x_m), m.grid_origin, ws.cell_start, ws.cell_end,
                          a.pos, a.rho, a.mass, a.kind, m.params, self._gauge_c], device=m.device)
        c = self._gauge_c.numpy().astype(np.float64)
        return self._gauge_z, c.reshape(m.n_tanks, len(gauges_x_m), -1)

    # ------------------------------------------------------------------ flaps (hinged bodies)
    @property
    def n_flaps(self) -> int:
        return len(self.model.flap_bodies)

    def _flap_index(self) -> np.ndarray:
        m = self.model
        return (np.arange(m.n_tanks)[:, None] * m.bodies_per_tank + np.array(m.flap_bodies)[None, :]).astype(int)

    def set_pto_damping(self, damping) -> None:
        """PTO damping nu (N m s/rad per m) of every flap: a scalar, (flaps,) or (tanks, flaps).

        Written into the Control device array in place, so a captured CUDA graph stays valid.
        """
        m = self.model
        nu = np.broadcast_to(np.asarray(damping, np.float64), (m.n_tanks, self.n_flaps))
        if not np.all(np.isfinite(nu)) or np.any(nu < 0):
            raise ValueError(f"PTO damping must be finite and >= 0 N m s/rad, got {damping!r}")
        full = self.control.pto_damping.numpy().copy()
        full[self._flap_index()] = nu
        self.control.pto_damping.assign(full.astype(np.float32))

    def flap_state(self) -> dict[str, np.ndarray]:
        """Per tank and flap (arrays of shape (tanks, flaps)): angle (rad), rate (rad/s), fluid torque about
        the hinge at the last step (N m per m), absorbed energy since t = 0 (J per m), PTO damping."""
        idx = self._flap_index()
        s = self.state
        return {"angle_rad": s.body_angle.numpy()[idx].astype(np.float64),
                "omega_rad_s": s.body_omega.numpy()[idx].astype(np.float64),
                "torque_n_m": s.body_torque.numpy()[idx].astype(np.float64),
                "energy_j": s.body_energy.numpy()[idx].astype(np.float64),
                "pto_damping": self.control.pto_damping.numpy()[idx].astype(np.float64)}

    # ------------------------------------------------------------------ save / restore
    def save_state(self) -> dict[str, np.ndarray]:
        """Complete host snapshot of State (and Control) to resume from or to branch several runs."""
        # .numpy() of a CPU array is a view: copy, or the snapshot would follow the live state.
        snap = {f"particles.{k}": getattr(self.state.particles, k).numpy().copy() for k in self.state.particles.names()}
        for k in ("clock", "steps", "body_disp", "body_angle", "body_lin_vel", "body_omega", "body_angle0",
                  "body_omega0", "body_torque", "body_energy"):
            snap[f"state.{k}"] = getattr(self.state, k).numpy().copy()
        for k in ("motion_kind", "pto_damping", "amp", "omega", "phase", "ramp_s"):
            snap[f"control.{k}"] = getattr(self.control, k).numpy().copy()
        return snap

    def load_state(self, snap: dict[str, np.ndarray]) -> None:
        for key, value in snap.items():
            group, name = key.split(".", 1)
            target = {"particles": self.state.particles, "state": self.state, "control": self.control}[group]
            arr = getattr(target, name)
            if arr.shape[0] != value.shape[0]:
                raise ValueError(f"snapshot entry {key} has shape {value.shape}, this simulator expects {arr.shape}")
            arr.assign(value)
        self.ws.fail_info.zero_()
        self._sort_in_place()


__all__ = ["Simulator", "Model", "State", "Control"]
