"""One time step of the WCSPH scheme, as its phases; each phase below launches its kernel(s).

Phases (function: kernel):

1. sort                ``sort_particles``: neighbours.compute_cell_keys (which also clears the cell
                       ranges), radix sort, gather_state
                       (which also writes each slot's EOS record: p / rho^2, c, V, rho, and carries
                       the last density-diffusion gradient), find_cell_ranges.
                       Also the first check: a particle outside its tank's grid.
2. density-diffusion gradient  ``density_gradient``: interactions.density_gradient_pass (renormalised
                       delta-SPH with sph.density_gradient = separate_pass only); and, with
                       sph.boundary_density = extrapolated, ``wall_pressure``: interactions.wall_pressure_pass
                       (the boundary particles' pressure from the fluid around them, before every force pass).
3. forces              ``forces``: interactions.force_pass, one fused neighbour loop summing the pair
                       terms (continuity, momentum with artificial viscosity, density diffusion, and
                       the shifting sums), each one ``@wp.func`` in kernels/interactions.py; the
                       step's first pass also sums the density-diffusion gradient (in_force_pass).
4. time step           ``time_step``: integrate.reduce_time_step_slots, compute_time_step (each tank's dt;
                       a collapsed dt is a failure).
5. bodies              ``bodies``: integrate.prescribed_body_motion (paddle), then bodies.hinge_torque_terms
                       and hinge_update (flaps; it sums its torque terms in id order).
6. integrate           ``predictor`` / ``corrector`` / ``verlet``: the particle update; the predictor
                       writes the mid-step EOS values; the corrector and Verlet apply shifting
                       (integrate.shifting_displacement) and run the checks (integrate.check_fluid:
                       non-finite values, density band, walls, above the walls); with
                       checks.max_excluded_fraction > 0 a particle out of its band or above the walls is
                       excluded instead and counted (Workspace.excluded); the one past the tank's share
                       fails it.
7. clock               ``advance_clock``: integrate.advance_clock (t += dt, landing on t_end).

The neighbour passes (2 and 3) go through the workspace's ParticleLauncher (solver.core.launch): one
launch on CUDA, the particle range split over run.cpu_threads threads on the CPU.

The symplectic step sorts once, into the workspace's second particle buffer, where the predictor
and the corrector's force pass both work; the corrector writes the step's result back into the
State's buffer slot for slot, so after a whole step the data is where it started (a captured CUDA
graph keeps valid pointers) and in the order of the step's cell lists. The corrector's stage reuses
the cell lists and the density-diffusion gradient of t^n: between the stages a particle moves by
|v| dt / 2 < 0.01 h (dt < CFL h / c0 with CFL 0.2, and |v| < c0 / 10), so a pair the lists miss is
one with q > 1.98, where the Wendland kernel's gradient is about 1e-5 of its peak (at CFL 0.6,
q > 1.94 and 2.5e-4); the gradient term is a correction of the diffusion, which itself changes
density by far less than 1 % over dt / 2.
DualSPHysics' symplectic step re-sorts and recomputes before its corrector.

The renormalised density-diffusion term needs each neighbour's density gradient <grad rho>^L, a
neighbour sum of its own, by default a pass of its own before the first force pass
(sph.density_gradient = separate_pass). With in_force_pass the step's first force pass sums it at
t^n while it reads the gradients the previous step's first pass left (carried through the sort):
the corrector then uses the gradient of t^n exactly as with a separate pass, and only the
predictor's diffusion lags, by one step; the step saves a whole neighbour pass. The gradient is part
of a tank's state: snapshots carry it, and a state without one (a fresh scene, an old checkpoint)
gets it from the separate pass.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import warp as wp

from .kernels import bodies as kb
from .kernels import integrate as ki
from .kernels import interactions as kf
from .kernels import neighbours as kn
from .kernels.common import DDT_RENORMALIZED, REDUCE_SLOTS
from .launch import ParticleLauncher, resolve_cpu_threads
from .model import Control, Model, ParticleArrays, State


@dataclass
class Workspace:
    """Scratch arrays of a step (nothing here outlives a step except the failure record and grad_rho,
    the density gradient that sph.density_gradient = in_force_pass reads at the next step)."""

    alt: ParticleArrays  # second particle buffer, target of the predictor's sort
    keys: wp.array  # int32, 2n (radix sort needs twice the count)
    perm: wp.array
    cell_start: wp.array
    cell_end: wp.array
    grad_rho: wp.array  # vec2 per slot: <grad rho>^L of the step's first force pass (t^n), in this step's order
    grad_lag: wp.array  # vec2 per slot: the previous step's, gathered into this step's order
    eos: wp.array  # vec4 per slot: (p / rho^2, c, V, rho), kernels.common.eos_values
    drho_dt: wp.array
    accel: wp.array
    grad_c: wp.array
    div_r: wp.array
    red_acc: wp.array
    red_visc: wp.array
    red_vel: wp.array
    tank_max: wp.array  # float (tanks, 3): each tank's maxima of the time-step criteria (acceleration, viscous, speed)
    fail_info: wp.array  # int32 (tanks, 4): [count, code, particle id, -] of each tank's first failure
    fail_vals: wp.array  # float64 (tanks, 4): [x, z, value, t]
    block: wp.array  # int32 [steps taken in the current block]
    running: wp.array  # int32 [1 while a healthy tank is short of its end time and the block has steps left]
    torque_terms: wp.array  # float per particle id: each hinged particle's share of its body's fluid torque
    excluded: wp.array  # int32 (tanks,): each tank's excluded particles, counted as they are excluded and recounted
    #                     from the kinds where a state is loaded (Simulator._recount_excluded)
    key_bits: int
    launcher: ParticleLauncher  # the neighbour passes' launches (split over run.cpu_threads on the CPU)

    @staticmethod
    def create(model: Model) -> "Workspace":
        n, dev = model.n, model.device
        total_cells = model.n_tanks * model.params.ncells
        slots = model.n_tanks * REDUCE_SLOTS
        return Workspace(
            alt=ParticleArrays.empty(n, dev),
            keys=wp.zeros(2 * n, wp.int32, device=dev), perm=wp.zeros(2 * n, wp.int32, device=dev),
            cell_start=wp.zeros(total_cells, wp.int32, device=dev), cell_end=wp.zeros(total_cells, wp.int32, device=dev),
            grad_rho=wp.zeros(n, wp.vec2, device=dev), grad_lag=wp.zeros(n, wp.vec2, device=dev),
            eos=wp.zeros(n, wp.vec4, device=dev),
            drho_dt=wp.zeros(n, float, device=dev),
            accel=wp.zeros(n, wp.vec2, device=dev), grad_c=wp.zeros(n, wp.vec2, device=dev),
            div_r=wp.zeros(n, float, device=dev),
            red_acc=wp.zeros(slots, float, device=dev), red_visc=wp.zeros(slots, float, device=dev),
            red_vel=wp.zeros(slots, float, device=dev), tank_max=wp.zeros((model.n_tanks, 3), float, device=dev),
            fail_info=wp.zeros((model.n_tanks, 4), wp.int32, device=dev),
            fail_vals=wp.zeros((model.n_tanks, 4), wp.float64, device=dev),
            block=wp.zeros(1, wp.int32, device=dev), running=wp.zeros(1, wp.int32, device=dev),
            torque_terms=wp.zeros(n, float, device=dev),
            excluded=wp.zeros(model.n_tanks, wp.int32, device=dev),
            key_bits=max(1, int(np.ceil(np.log2(total_cells + 1)))),
            launcher=ParticleLauncher(dev, n, resolve_cpu_threads(model.config.run.cpu_threads),
                                      block_dim=model.config.run.cuda_block_dim))


# ---------------------------------------------------------------- 1. sort (and the EOS values)
def sort_particles(model: Model, src: ParticleArrays, dst: ParticleArrays, ws: Workspace, state: State,
                   with_previous: bool = False, carry_gradient: bool = False):
    """Cell keys of src, radix sort, gather src into dst in cell order (with each slot's EOS values, the
    last gradient grad_rho into grad_lag where ``carry_gradient``, and the previous-step velocity and
    density where ``with_previous``), cell lists of dst."""
    n, dev = model.n, model.device
    wp.launch(kn.compute_cell_keys, n, inputs=[src.pos, model.world, src.pid, model.grid_origin, model.params,
                                                ws.keys, ws.perm, ws.fail_info, ws.fail_vals, state.clock,
                                                ws.cell_start, ws.cell_end, n], device=dev)
    wp.utils.radix_sort_pairs(ws.keys, ws.perm, n, end_bit=ws.key_bits)
    wp.launch(kn.gather_state, n, inputs=[ws.perm, model.params, int(with_previous), int(carry_gradient), src.pos,
                                           src.vel, src.rho, src.vel0, src.rho0, src.pid, src.kind, src.mass, dst.pos,
                                           dst.vel, dst.rho, dst.vel0, dst.rho0, dst.pid, dst.kind, dst.mass, ws.eos,
                                           ws.grad_rho, ws.grad_lag], device=dev)
    wp.launch(kn.find_cell_ranges, n, inputs=[ws.keys, n, ws.cell_start, ws.cell_end], device=dev)


# ---------------------------------------------------------------- 2. density-diffusion gradient
def gradient_in_force_pass(model: Model) -> bool:
    return model.params.ddt_kind == DDT_RENORMALIZED and model.config.sph.density_gradient == "in_force_pass"


def density_gradient(model: Model, a: ParticleArrays, ws: Workspace):
    """<grad rho>^L of the renormalised delta-SPH term into ws.grad_rho; nothing for the other variants."""
    p = model.params
    if p.ddt_kind != DDT_RENORMALIZED:
        return
    ws.launcher.launch(kf.density_gradient_pass, [ws.keys, ws.cell_start, ws.cell_end, a.pos, ws.eos, a.kind, p,
                                                  ws.grad_rho])


# ---------------------------------------------------------------- 2b. boundary pressure
def wall_pressure(model: Model, a: ParticleArrays, ws: Workspace):
    """sph.boundary_density = extrapolated: the fixed walls' density and EOS records from the fluid
    around them, before a force pass reads them; nothing for DBC's continuity."""
    if not model.params.walls_extrapolated:
        return
    ws.launcher.launch(kf.wall_pressure_pass, [ws.keys, ws.cell_start, ws.cell_end, a.pos, a.kind, a.mass,
                                               model.params, a.rho, ws.eos])


# ---------------------------------------------------------------- 3. forces (continuity, momentum, diffusion, shifting sums)
def forces(model: Model, a: ParticleArrays, ws: Workspace, with_shift_terms: bool, reduce_dt: bool,
           first_pass: bool = False):
    """The force pass; the step's first (``first_pass``) also sums the density gradient when it is
    in_force_pass (reading the previous step's, writing this step's)."""
    with_gradient = first_pass and gradient_in_force_pass(model)
    grad_in = ws.grad_lag if with_gradient else ws.grad_rho
    kernel = kf.FORCE_PASSES[(with_shift_terms, reduce_dt, with_gradient)]
    ws.launcher.launch(kernel, [ws.keys, ws.cell_start, ws.cell_end, a.pos, a.vel, ws.eos, a.kind, grad_in,
                                model.params, ws.grad_rho, ws.drho_dt, ws.accel, ws.grad_c, ws.div_r,
                                ws.red_acc, ws.red_visc, ws.red_vel], with_slots=True)


# ---------------------------------------------------------------- 4. time step
def time_step(model: Model, state: State, ws: Workspace, a: ParticleArrays):
    """Each tank's dt from its own criteria (0 for a tank at its end time or failed): the slots' maxima
    by one thread per slot (a single thread per tank looping over its slots took a sixth of a small
    tank's step), then the criteria per tank."""
    wp.launch(ki.reduce_time_step_slots, model.n_tanks * REDUCE_SLOTS,
              inputs=[ws.red_acc, ws.red_visc, ws.red_vel, ws.tank_max], device=model.device)
    wp.launch(ki.compute_time_step, model.n_tanks, inputs=[model.params, ws.tank_max, state.clock, ws.fail_info,
                                                            ws.fail_vals, a.pid], device=model.device)


# ---------------------------------------------------------------- 5. bodies
def bodies(model: Model, state: State, control: Control, ws: Workspace, a: ParticleArrays, time_fraction: float,
           stage: int):
    """Prescribed bodies' poses at t + time_fraction dt; hinged bodies' fluid torque from the last force
    pass, then their hinge equation (one stage)."""
    if model.n_bodies == 0:
        return
    wp.launch(ki.prescribed_body_motion, model.n_bodies,
              inputs=[state.clock, model.bodies_per_tank, time_fraction, control.motion_kind, control.amp, control.omega, control.phase,
                      control.ramp_s, state.body_disp, state.body_angle, state.body_lin_vel, state.body_omega],
              device=model.device)
    if not model.flap_bodies:
        return
    wp.launch(kb.hinge_torque_terms, model.n, inputs=[a.kind, a.pid, model.body_of, a.pos, ws.accel, a.mass,
                                                       model.ref_pos, model.body_pivot, ws.torque_terms], device=model.device)
    wp.launch(kb.hinge_update, model.n_bodies,
              inputs=[model.params, state.clock, model.bodies_per_tank, stage, control.motion_kind, model.body_inertia, model.body_mass,
                      model.body_cg, model.body_angle_limit, control.pto_damping, model.body_particles, ws.torque_terms,
                      state.body_angle,
                      state.body_omega, state.body_angle0, state.body_omega0, state.body_torque, state.body_energy],
              device=model.device)


# ---------------------------------------------------------------- 6. integrate (shifting applied, checks)
def _body_poses(model: Model, state: State) -> ki.BodyPoses:
    poses = ki.BodyPoses()
    poses.body_of, poses.ref_pos, poses.pivot = model.body_of, model.ref_pos, model.body_pivot
    poses.disp, poses.angle = state.body_disp, state.body_angle
    poses.lin_vel, poses.omega = state.body_lin_vel, state.body_omega
    return poses


def predictor(model: Model, state: State, ws: Workspace, b: ParticleArrays):
    """Half step from t^n to t^n+1/2; the start-of-step values go to the *0 arrays."""
    wp.launch(ki.symplectic_predictor, model.n, inputs=[model.params, state.clock, b.kind, b.pid, model.world,
                                                         _body_poses(model, state), ws.drho_dt, ws.accel, b.mass, b.pos,
                                                         b.vel, b.rho, b.pos0, b.vel0, b.rho0, ws.eos],
              device=model.device)


def corrector(model: Model, state: State, ws: Workspace, b: ParticleArrays, a: ParticleArrays):
    """Full step from t^n with the mid-step rates in b, shifting, checks; the result goes to a."""
    wp.launch(ki.symplectic_corrector, model.n, inputs=[model.params, state.clock, b.kind, b.pid, model.world, model.bounds,
                                                         model.damping, _body_poses(model, state), ws.drho_dt, ws.accel,
                                                         ws.grad_c, ws.div_r, b.pos, b.vel, b.rho, b.pos0, b.vel0, b.rho0,
                                                         b.mass, a.pos, a.vel, a.rho, a.pid, a.kind, a.mass,
                                                         ws.excluded, ws.fail_info, ws.fail_vals], device=model.device)


def verlet(model: Model, state: State, ws: Workspace, b: ParticleArrays):
    """Leapfrog (or Euler) update in the sorted buffer, shifting, checks."""
    wp.launch(ki.verlet_update, model.n, inputs=[model.params, state.clock, state.steps, b.kind, b.pid, model.world,
                                                  model.bounds, model.damping, _body_poses(model, state), ws.drho_dt,
                                                  ws.accel, ws.grad_c, ws.div_r, b.pos, b.vel, b.rho, b.vel0, b.rho0,
                                                  ws.excluded, ws.fail_info, ws.fail_vals],
              device=model.device)


# ---------------------------------------------------------------- 7. clock
def advance_clock(model: Model, state: State):
    wp.launch(ki.advance_clock, model.n_tanks, inputs=[state.clock, state.steps], device=model.device)


# ---------------------------------------------------------------- the steps
def rates(model: Model, state: State, ws: Workspace, src: ParticleArrays, dst: ParticleArrays,
          with_shift_terms: bool, with_previous: bool = False):
    """Phases 1-3 at the start of a step: sort src into dst, the density gradient and the forces on dst
    (with the time-step reductions)."""
    lagged = gradient_in_force_pass(model)
    sort_particles(model, src, dst, ws, state, with_previous=with_previous, carry_gradient=lagged)
    if not lagged:
        density_gradient(model, dst, ws)
    wall_pressure(model, dst, ws)
    forces(model, dst, ws, with_shift_terms=with_shift_terms, reduce_dt=True, first_pass=True)


def step_symplectic(model: Model, state: State, control: Control, ws: Workspace):
    a, b = state.particles, ws.alt
    # Predictor: sort into b, rates at t^n, time step from them, half step to t^n+1/2.
    rates(model, state, ws, a, b, with_shift_terms=False)
    time_step(model, state, ws, b)
    bodies(model, state, control, ws, b, 0.5, kb.STAGE_PREDICT)
    predictor(model, state, ws, b)
    # Corrector: forces at t^n+1/2 (same cell lists and density gradient, with shifting sums), full
    # step from t^n, written back into a.
    wall_pressure(model, b, ws)
    forces(model, b, ws, with_shift_terms=True, reduce_dt=False)
    bodies(model, state, control, ws, b, 1.0, kb.STAGE_CORRECT)
    corrector(model, state, ws, b, a)
    advance_clock(model, state)


def step_verlet(model: Model, state: State, control: Control, ws: Workspace):
    a, b = state.particles, ws.alt
    # Forces at t^n, time step, leapfrog (or Euler) update in the sorted buffer, copied back.
    rates(model, state, ws, a, b, with_shift_terms=True, with_previous=True)
    time_step(model, state, ws, b)
    bodies(model, state, control, ws, b, 1.0, kb.STAGE_EULER)
    verlet(model, state, ws, b)
    a.assign_from(b)
    advance_clock(model, state)


STEPPERS = {"symplectic": step_symplectic, "verlet": step_verlet}
