"""Simulator: owns Model, State, Control and Workspace; advances each tank to a time exactly; checks health.

Every tank of a batch keeps its own clock and time step, fails alone and can be saved or restored
alone, so a tank's trajectory is the same in a batch as on its own. Steps are launched in blocks of
at most ``run.block_steps``: a block loops (``wp.capture_while``) while a healthy tank is short of
its end time, so a call costs only the steps its slowest tank needs. On CUDA a block is captured
once as a graph and replayed. After each block the host reads the clocks and the failure records
(two small copies), so a diverging tank is seen within one block.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass

import numpy as np
import warp as wp

from ..config import Config
from ..errors import SimulationDiverged
from .kernels import bodies, common, integrate, interactions, neighbours, tanks
from .constants import (CLOCK_COLUMNS, CLOCK_T, EOS_GAMMA, KIND_EXCLUDED, FAIL_CODE, FAIL_COUNT, FAIL_PARTICLE, FAIL_TIME, FAIL_VALUE, FAIL_X,
                        FAIL_Z)
from .model import PARTICLE_FIELDS, Control, Model, ParticleArrays, State, build
from .step import STEPPERS, Workspace, density_gradient, sort_particles

FAILURE_REASONS = {
    common.FAIL_NONFINITE: "non-finite position, velocity or density (NaN/inf)",
    common.FAIL_DENSITY: "fluid density outside the allowed band (checks.max_density_deviation)",
    common.FAIL_DOMAIN: "particle left the domain (above the walls or outside the cell grid)",
    common.FAIL_WALL: "fluid particle passed through a wall (checks.wall_tolerance_dp)",
    common.FAIL_DT: "time step collapsed below checks.min_dt_fraction of the acoustic step (or non-finite forces)",
    common.FAIL_EXCLUDED: "more fluid particles excluded (density out of its band or above the walls) than checks.max_excluded_fraction allows (the value: the most allowed; the particle: the one past it, where its step took it)",
}

# Largest PTO damping accepted (N m s/rad per m): far beyond any real PTO (the paper's are 10-100),
# where the implicit hinge update holds a flap practically still; the float32 Control array holds it.
PTO_DAMPING_MAX = 1.0e9

BODY_STATE_FIELDS = ("body_disp", "body_angle", "body_lin_vel", "body_omega", "body_angle0", "body_omega0",
                     "body_torque", "body_energy")
CONTROL_FIELDS = ("motion_kind", "pto_damping", "amp", "omega", "phase", "ramp_s")


@dataclass
class TankSnapshot:
    """One tank's complete state on the device: particles in their slot order (ids local to the tank),
    its cell ranges, the density-diffusion gradient of its last step, body state, Control rows, clock
    row [t, dt, t_end, dt_prev] and step count."""

    particles: ParticleArrays
    cell_start: wp.array
    cell_end: wp.array
    grad_rho: wp.array
    bodies: dict  # BODY_STATE_FIELDS -> array of bodies_per_tank rows
    control: dict  # CONTROL_FIELDS -> array of bodies_per_tank rows
    clock: wp.array  # float64 (1, CLOCK_COLUMNS)
    steps: wp.array  # int32 (1,)

    @property
    def time_s(self) -> float:
        return float(self.clock.numpy()[0, CLOCK_T])

    def to_numpy(self) -> dict[str, np.ndarray]:
        """Host copy, keyed like :meth:`Simulator.save_state` (for ``np.savez``)."""
        out = {f"particles.{k}": getattr(self.particles, k).numpy().copy() for k in self.particles.names()}
        out["cells.start"] = self.cell_start.numpy().copy()
        out["cells.end"] = self.cell_end.numpy().copy()
        out["workspace.grad_rho"] = self.grad_rho.numpy().copy()
        out.update({f"state.{k}": v.numpy().copy() for k, v in self.bodies.items()})
        out.update({f"control.{k}": v.numpy().copy() for k, v in self.control.items()})
        out["state.clock"] = self.clock.numpy().copy()
        out["state.steps"] = self.steps.numpy().copy()
        return out


def _clock_rows(value: np.ndarray, n_tanks: int) -> np.ndarray:
    """A saved clock as this simulator's (tanks, CLOCK_COLUMNS) rows: a checkpoint of one batch-wide clock
    is a single row for every tank, and one written before the clock kept dt_prev gets dt_prev = 0 (the
    next Verlet step then leaps over 2 dt, as it did)."""
    value = np.atleast_2d(value)
    if value.shape[0] == 1 and n_tanks > 1:
        value = np.tile(value, (n_tanks, 1))
    if value.shape[1] < CLOCK_COLUMNS:
        value = np.hstack([value, np.zeros((value.shape[0], CLOCK_COLUMNS - value.shape[1]))])
    return value


def _host_shape(arr: wp.array, rows: int | None = None) -> tuple:
    """Shape of ``arr.numpy()`` (vector dtypes add their length), with the leading axis replaced by ``rows``."""
    lead = arr.shape if rows is None else (rows,) + tuple(arr.shape[1:])
    return tuple(lead) + tuple(getattr(arr.dtype, "_shape_", ()))


def _copy_rows(dst: wp.array, dst_row: int, src: wp.array, src_row: int, rows: int) -> None:
    """Copies ``rows`` leading-axis rows of ``src`` (from src_row) into ``dst`` (at dst_row), on the device."""
    if rows == 0:
        return
    width = int(np.prod(src.shape[1:])) if src.ndim > 1 else 1
    wp.copy(dst.flatten(), src.flatten(), dest_offset=dst_row * width, src_offset=src_row * width, count=rows * width)


class Simulator:
    """A batch of SPH tanks of one scene on one Warp device; each tank has its own clock."""

    def __init__(self, scene, device: str | None = None, use_graphs: bool = True):
        """``scene``: what ``solver.scene.build.build_scene(cfg)`` built (its ``config`` and ``layout`` are used)."""
        if isinstance(scene, Config) or not (hasattr(scene, "config") and hasattr(scene, "layout")):
            raise TypeError("Simulator takes a built scene, Simulator(build_scene(cfg), device) "
                            f"(solver.build_scene), not {type(scene).__name__}")
        self.scene = scene
        self.config = cfg = scene.config
        self.model, self.state, self.control = build(cfg, scene.layout, device)
        self.ws = Workspace.create(self.model)
        self._stepper = STEPPERS[cfg.sph.integrator]
        self.block_steps = cfg.run.block_steps
        self.use_graphs = use_graphs and self.model.device.is_cuda
        self._graph = None
        self._t_end = wp.zeros(self.model.n_tanks, wp.float64, device=self.model.device)
        self.compile_time_s = self._load_kernels()
        self.wall_time_s = 0.0  # time spent inside advance_to
        self._sort_in_place()
        self._recount_excluded()

    def _sort_in_place(self, with_gradient: bool = False):
        """Sorts State by cell (through the workspace buffer) so cell lists match the State arrays.

        The density-diffusion gradient (ws.grad_rho) is carried along where ``with_gradient`` (a
        snapshot's), else computed afresh for the sorted state (solver.core.step: the step's first
        force pass reads the last step's)."""
        a, b, ws = self.state.particles, self.ws.alt, self.ws
        sort_particles(self.model, a, b, ws, self.state, with_previous=True, carry_gradient=with_gradient)
        a.assign_from(b)
        if with_gradient:
            wp.copy(ws.grad_rho, ws.grad_lag)
        else:
            density_gradient(self.model, a, ws)

    # ------------------------------------------------------------------ setup
    def _load_kernels(self) -> float:
        t0 = time.perf_counter()
        from .kernels import gauges

        for module in (neighbours, interactions, integrate, gauges, bodies, tanks):
            wp.load_module(module, device=self.model.device)
        return time.perf_counter() - t0

    @property
    def device_name(self) -> str:
        d = self.model.device
        return f"{d.alias} ({d.name})"

    @property
    def n_tanks(self) -> int:
        return self.model.n_tanks

    # ------------------------------------------------------------------ stepping
    def _count_running(self, count_step: int):
        m, s, ws = self.model, self.state, self.ws
        wp.launch(integrate.count_running, 1, inputs=[s.clock, ws.fail_info, m.n_tanks, ws.block, self.block_steps,
                                                      s.batch_steps, count_step, ws.running], device=m.device)

    def _step_and_count(self):
        self._stepper(self.model, self.state, self.control, self.ws)
        self._count_running(1)

    def _block(self):
        """Up to block_steps steps, stopping as soon as every healthy tank has reached its end time."""
        self.ws.block.zero_()
        self._count_running(0)
        wp.capture_while(self.ws.running, self._step_and_count)

    def _run_block(self):
        if not self.use_graphs:
            self._block()
            return
        if self._graph is None:
            # The first block runs eagerly (it also warms the sort's temporary allocations); later
            # blocks replay its capture. A driver without conditional graph nodes stays eager.
            self._block()
            try:
                with wp.ScopedCapture(device=self.model.device) as capture:
                    self._block()
                self._graph = capture.graph
            except Exception as exc:
                warnings.warn(f"CUDA graph capture failed ({exc}); stepping without graphs (slower: one host "
                              "read per step)", RuntimeWarning, stacklevel=2)
                self.use_graphs = False
                self._graph = None
            return
        wp.capture_launch(self._graph)

    def _end_times(self, t_end_s) -> np.ndarray:
        """Validated per-tank end times (s): finite, of shape () or (tanks,), not before a healthy tank's clock."""
        n = self.model.n_tanks
        try:
            t_end = np.asarray(t_end_s, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"advance_to: t_end_s must be a time in s or an array of shape (tanks,) = ({n},), "
                             f"got {t_end_s!r}") from None
        if t_end.shape not in ((), (n,)):
            raise ValueError(f"advance_to: t_end_s must be a scalar or of shape (tanks,) = ({n},), got shape {t_end.shape}")
        t_end = np.broadcast_to(t_end, (n,)).copy()
        clock = self.tank_times_s()
        healthy = self.ws.fail_info.numpy()[:, FAIL_COUNT] == 0
        for w in range(n):
            if not np.isfinite(t_end[w]):
                raise ValueError(f"advance_to: t_end_s = {float(t_end[w])!r} s (tank {w}) is not a finite time; "
                                 f"the clock reads {clock[w]:.9g} s")
            if healthy[w] and t_end[w] < clock[w]:
                raise ValueError(f"advance_to: t_end_s = {t_end[w]:.9g} s (tank {w}) is earlier than the tank's "
                                 f"clock, {clock[w]:.9g} s; time only runs forward")
        return t_end

    def _set_end_times(self, t_end_s: np.ndarray) -> None:
        """Writes each tank's end time (s, (tanks,)) into its clock row on the device."""
        self._t_end.assign(t_end_s)
        wp.launch(tanks.set_end_times, self.model.n_tanks, inputs=[self.state.clock, self._t_end], device=self.model.device)

    def advance_to(self, t_end_s, on_block=None, raise_on_divergence: bool = True) -> list[int]:
        """Steps every tank until its own clock reads exactly its end time ``t_end_s`` (s).

        ``t_end_s``: one time for all tanks, or an array (tanks,). A tank already there takes no step.
        A tank that fails is frozen at its failing step while the others go on. With
        ``raise_on_divergence`` (the default) a failure raises :class:`SimulationDiverged` at the end of
        the block that saw it; otherwise the call returns the failed tanks' indices (see :meth:`failures`).
        ``on_block(t)`` is called after each block with the earliest clock of the healthy tanks.
        """
        t_end = self._end_times(t_end_s)
        self._set_end_times(t_end)
        t0 = time.perf_counter()
        try:
            while True:
                self._run_block()
                clock = self.state.clock.numpy()[:, CLOCK_T]
                failed = self.ws.fail_info.numpy()[:, FAIL_COUNT] > 0
                if raise_on_divergence and failed.any():
                    raise self.failures()[int(np.argmax(failed))]
                if on_block is not None and not failed.all():
                    on_block(float(clock[~failed].min()))
                if np.all(failed | (clock >= t_end)):
                    return [int(w) for w in np.nonzero(failed)[0]]
        finally:
            self.wall_time_s += time.perf_counter() - t0

    def advance_steps(self, n_steps: int) -> None:
        """Takes at least ``n_steps`` time steps (whole blocks) with no end time in sight (benchmarks)."""
        self._set_end_times(np.full(self.model.n_tanks, 1.0e30))
        target = self.batch_steps + n_steps
        t0 = time.perf_counter()
        try:
            while self.batch_steps < target:
                self._run_block()
                failures = self.failures()
                if failures:
                    raise failures[min(failures)]
        finally:
            self.wall_time_s += time.perf_counter() - t0

    def failures(self) -> dict[int, SimulationDiverged]:
        """The tanks whose failure record is set, each with what failed, where and when."""
        info = self.ws.fail_info.numpy()
        failed = np.nonzero(info[:, FAIL_COUNT] > 0)[0]
        if len(failed) == 0:
            return {}
        vals = self.ws.fail_vals.numpy()
        steps = self.tank_steps()
        npt = self.model.n_per_tank
        out = {}
        for w in failed:
            pid = int(info[w, FAIL_PARTICLE])
            code = int(info[w, FAIL_CODE])
            out[int(w)] = SimulationDiverged(
                reason=FAILURE_REASONS.get(code, f"failure code {code}"), time_s=float(vals[w, FAIL_TIME]),
                step=int(steps[w]), particle=pid % npt if pid >= 0 else -1, tank=int(w),
                position_m=(float(vals[w, FAIL_X]), float(vals[w, FAIL_Z])), value=float(vals[w, FAIL_VALUE]))
        return out

    # ------------------------------------------------------------------ read-back
    def tank_times_s(self) -> np.ndarray:
        """Each tank's clock (s), float64 (tanks,)."""
        return self.state.clock.numpy()[:, CLOCK_T].copy()

    @property
    def time_s(self) -> float:
        """The clock of the batch (s): common to all tanks after ``advance_to`` one time; else the earliest."""
        return float(self.tank_times_s().min())

    def tank_steps(self) -> np.ndarray:
        """Time steps each tank has taken (dt > 0), int (tanks,)."""
        return self.state.steps.numpy().astype(np.int64)

    @property
    def steps(self) -> int:
        """Time steps of the tank that took the most."""
        return int(self.tank_steps().max())

    @property
    def batch_steps(self) -> int:
        """Steps launched for the whole batch so far (what the batch cost)."""
        return int(self.state.batch_steps.numpy()[0])

    def excluded_particles(self) -> np.ndarray:
        """Each tank's fluid particles excluded so far (checks.max_excluded_fraction), int (tanks,)."""
        return self.ws.excluded.numpy().astype(np.int64)

    def _recount_excluded(self) -> None:
        """Workspace.excluded from the particles' kinds, after a state was loaded or a tank restored."""
        a = self.state.particles
        tank = self.model.world.numpy()[a.pid.numpy()]
        counts = np.bincount(tank[a.kind.numpy() == KIND_EXCLUDED], minlength=self.model.n_tanks)
        self.ws.excluded.assign(counts.astype(np.int32))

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
        out["pressure"] = p.eos_b * (x**EOS_GAMMA - 1.0)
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

        Each value must be finite and within [0, PTO_DAMPING_MAX]. Written into the Control device
        array in place, so a captured CUDA graph stays valid.
        """
        m = self.model
        shape = (m.n_tanks, self.n_flaps)
        if self.n_flaps == 0:
            raise ValueError("set_pto_damping: this scene has no flaps (flaps.count = 0)")
        try:
            arr = np.asarray(damping, np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"set_pto_damping: damping must be numbers in N m s/rad per m, got {damping!r}") from None
        if arr.shape not in ((), (self.n_flaps,), shape):
            raise ValueError(f"set_pto_damping: damping must be a scalar, of shape (flaps,) = ({self.n_flaps},) or "
                             f"(tanks, flaps) = {shape}; got shape {arr.shape}")
        nu = np.broadcast_to(arr, shape)
        bad = ~(np.isfinite(nu) & (nu >= 0.0) & (nu <= PTO_DAMPING_MAX))
        if bad.any():
            w, f = (int(i) for i in np.argwhere(bad)[0])
            raise ValueError(f"set_pto_damping: PTO damping of tank {w}, flap {f} is {float(nu[w, f])!r}; it must be finite and "
                             f"within [0, {PTO_DAMPING_MAX:g}] N m s/rad per m")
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
        for k in ("clock", "steps", "batch_steps") + BODY_STATE_FIELDS:
            snap[f"state.{k}"] = getattr(self.state, k).numpy().copy()
        for k in CONTROL_FIELDS:
            snap[f"control.{k}"] = getattr(self.control, k).numpy().copy()
        snap["workspace.grad_rho"] = self.ws.grad_rho.numpy().copy()
        return snap

    def load_state(self, snap: dict[str, np.ndarray]) -> None:
        n = self.model.n_tanks
        for key, value in snap.items():
            group, name = key.split(".", 1)
            target = {"particles": self.state.particles, "state": self.state, "control": self.control,
                      "workspace": self.ws}[group]
            arr = getattr(target, name)
            if name == "clock":
                value = _clock_rows(value, n)
            elif name == "steps" and value.shape == (1,):
                value = np.repeat(value, n)
            if _host_shape(arr) != value.shape:
                raise ValueError(f"snapshot entry {key} has shape {value.shape}, this simulator expects {_host_shape(arr)}")
            arr.assign(value)
        self.ws.fail_info.zero_()
        self.ws.fail_vals.zero_()
        # A checkpoint written before the gradient was state has none: it is computed for the loaded state.
        self._sort_in_place(with_gradient="workspace.grad_rho" in snap)
        self._recount_excluded()

    def _tank_blocks(self):
        """(name, batch array, rows per tank) of everything that makes up one tank."""
        m, s, c, ws = self.model, self.state, self.control, self.ws
        nb = m.bodies_per_tank
        blocks = [(f"particles.{k}", getattr(s.particles, k), m.n_per_tank) for k in s.particles.names()]
        blocks += [("cells.start", ws.cell_start, m.params.ncells), ("cells.end", ws.cell_end, m.params.ncells),
                   ("workspace.grad_rho", ws.grad_rho, m.n_per_tank)]
        blocks += [(f"state.{k}", getattr(s, k), nb) for k in BODY_STATE_FIELDS]
        blocks += [(f"control.{k}", getattr(c, k), nb) for k in CONTROL_FIELDS]
        blocks += [("state.clock", s.clock, 1), ("state.steps", s.steps, 1)]
        return blocks

    def _check_tank(self, tank) -> int:
        if not (isinstance(tank, (int, np.integer)) and 0 <= int(tank) < self.model.n_tanks):
            raise ValueError(f"tank must be an integer in [0, {self.model.n_tanks}), got {tank!r}")
        return int(tank)

    def _snapshot_arrays(self, arrays: dict) -> TankSnapshot:
        p = ParticleArrays(**{k: arrays[f"particles.{k}"] for k in PARTICLE_FIELDS})
        return TankSnapshot(particles=p, cell_start=arrays["cells.start"], cell_end=arrays["cells.end"],
                            grad_rho=arrays["workspace.grad_rho"],
                            bodies={k: arrays[f"state.{k}"] for k in BODY_STATE_FIELDS},
                            control={k: arrays[f"control.{k}"] for k in CONTROL_FIELDS},
                            clock=arrays["state.clock"], steps=arrays["state.steps"])

    def save_tank(self, tank: int) -> TankSnapshot:
        """A device copy of one tank (call between advances; its slots are those of the last sort)."""
        w = self._check_tank(tank)
        m, dev = self.model, self.model.device
        npt = m.n_per_tank
        arrays = {}
        for name, arr, rows in self._tank_blocks():
            dst = wp.empty((rows,) + arr.shape[1:], dtype=arr.dtype, device=dev)
            _copy_rows(dst, 0, arr, w * rows, rows)
            arrays[name] = dst
        # Indices into the particle arrays become local to the tank.
        wp.launch(tanks.shift_ids, npt, inputs=[arrays["particles.pid"], 0, -w * npt], device=dev)
        wp.launch(tanks.shift_cell_ranges, m.params.ncells, inputs=[arrays["cells.start"], arrays["cells.end"], 0, -w * npt],
                  device=dev)
        return self._snapshot_arrays(arrays)

    def restore_tank(self, tank: int, snap: TankSnapshot) -> None:
        """Puts a saved tank into ``tank`` (clock, paddle, bodies and all); the other tanks are untouched."""
        w = self._check_tank(tank)
        m, dev = self.model, self.model.device
        npt = m.n_per_tank
        arrays = {f"particles.{k}": getattr(snap.particles, k) for k in snap.particles.names()}
        arrays.update({"cells.start": snap.cell_start, "cells.end": snap.cell_end, "workspace.grad_rho": snap.grad_rho,
                       "state.clock": snap.clock,
                       "state.steps": snap.steps})
        arrays.update({f"state.{k}": v for k, v in snap.bodies.items()})
        arrays.update({f"control.{k}": v for k, v in snap.control.items()})
        for name, arr, rows in self._tank_blocks():
            src = arrays[name]
            if src.shape != (rows,) + arr.shape[1:] or src.dtype != arr.dtype:
                raise ValueError(f"tank snapshot entry {name} has shape {src.shape}, this simulator expects "
                                 f"{(rows,) + arr.shape[1:]} (a snapshot of another scene?)")
        for name, arr, rows in self._tank_blocks():
            _copy_rows(arr, w * rows, arrays[name], 0, rows)
        wp.launch(tanks.shift_ids, npt, inputs=[self.state.particles.pid, w * npt, w * npt], device=dev)
        wp.launch(tanks.shift_cell_ranges, m.params.ncells,
                  inputs=[self.ws.cell_start, self.ws.cell_end, w * m.params.ncells, w * npt], device=dev)
        wp.launch(tanks.clear_failure, 4, inputs=[self.ws.fail_info, self.ws.fail_vals, w], device=dev)
        self._recount_excluded()

    def tank_snapshot_from_numpy(self, arrays: dict[str, np.ndarray]) -> TankSnapshot:
        """A :class:`TankSnapshot` on this simulator's device from :meth:`TankSnapshot.to_numpy` output."""
        dev = self.model.device
        out = {}
        for name, arr, rows in self._tank_blocks():
            if name not in arrays:
                raise ValueError(f"tank snapshot lacks entry {name}")
            value = np.asarray(arrays[name])
            if name == "state.clock":
                value = _clock_rows(value, 1)
            expected = _host_shape(arr, rows)
            if value.shape != expected:
                raise ValueError(f"tank snapshot entry {name} has shape {value.shape}, this simulator expects "
                                 f"{expected} (a snapshot of another scene?)")
            out[name] = wp.array(value, dtype=arr.dtype, device=dev)
        return self._snapshot_arrays(out)


__all__ = ["Simulator", "TankSnapshot", "Model", "State", "Control", "PTO_DAMPING_MAX"]
