"""One time step of the WCSPH scheme, as its phases; each phase below launches its kernel(s).

Phases (function: kernel):

1. sort                ``sort_particles``: neighbours.compute_cell_keys, radix sort, gather_state,
                       find_cell_ranges. Also the first check: a particle outside its tank's grid.
2. equation of state   ``equation_of_state``: interactions.particle_eos (p / rho^2, c, V per particle).
3. density-diffusion gradient  ``density_gradient``: interactions.density_gradient_pass (renormalised
                       delta-SPH only).
4. forces              ``forces``: interactions.force_pass, one fused neighbour loop summing the pair
                       terms (continuity, momentum with artificial viscosity, density diffusion, and
                       the shifting sums), each one ``@wp.func`` in kernels/interactions.py.
5. time step           ``time_step``: integrate.compute_time_step (each tank's dt; a collapsed dt is a failure).
6. bodies              ``bodies``: integrate.prescribed_body_motion (paddle), then bodies.hinge_torque_terms,
                       sum_body_torque and hinge_update (flaps).
7. integrate           ``predictor`` / ``corrector`` / ``verlet``: the particle update; the corrector and
                       Verlet apply shifting (integrate.shifting_displacement) and run the checks
                       (integrate.check_fluid: non-finite values, density band, walls).
8. clock               ``advance_clock``: integrate.advance_clock (t += dt, landing on t_end).

The symplectic step sorts twice (before the predictor and before the corrector pass). The
predictor works in the workspace's second particle buffer and the corrector sorts back into the
State's buffer, so after a whole step the data is where it started: a captured CUDA graph keeps
valid pointers without copies.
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
from .model import Control, Model, ParticleArrays, State


@dataclass
class Workspace:
    """Scratch arrays of a step (nothing here outlives a step except the failure record)."""

    alt: ParticleArrays  # second particle buffer, target of the predictor's sort
    keys: wp.array  # int32, 2n (radix sort needs twice the count)
    perm: wp.array
    cell_start: wp.array
    cell_end: wp.array
    grad_rho: wp.array
    press_term: wp.array  # p / rho^2 per slot (Pa m^6/kg^2)
    sound: wp.array  # speed of sound per slot (m/s)
    volume: wp.array  # m / rho per slot (m^2 per m of width)
    drho_dt: wp.array
    accel: wp.array
    grad_c: wp.array
    div_r: wp.array
    red_acc: wp.array
    red_visc: wp.array
    red_vel: wp.array
    fail_info: wp.array  # int32 (tanks, 4): [count, code, particle id, -] of each tank's first failure
    fail_vals: wp.array  # float64 (tanks, 4): [x, z, value, t]
    block: wp.array  # int32 [steps taken in the current block]
    running: wp.array  # int32 [1 while a healthy tank is short of its end time and the block has steps left]
    torque_terms: wp.array  # float per particle id: each hinged particle's share of its body's fluid torque
    torque: wp.array  # float per body: fluid torque about the hinge, summed by the current stage
    key_bits: int

    @staticmethod
    def create(model: Model) -> "Workspace":
        n, dev = model.n, model.device
        total_cells = model.n_tanks * model.params.ncells
        slots = model.n_tanks * REDUCE_SLOTS
        return Workspace(
            alt=ParticleArrays.empty(n, dev),
            keys=wp.zeros(2 * n, wp.int32, device=dev), perm=wp.zeros(2 * n, wp.int32, device=dev),
            cell_start=wp.zeros(total_cells, wp.int32, device=dev), cell_end=wp.zeros(total_cells, wp.int32, device=dev),
            grad_rho=wp.zeros(n, wp.vec2, device=dev), press_term=wp.zeros(n, float, device=dev),
            sound=wp.zeros(n, float, device=dev), volume=wp.zeros(n, float, device=dev), drho_dt=wp.zeros(n, float, device=dev),
            accel=wp.zeros(n, wp.vec2, device=dev), grad_c=wp.zeros(n, wp.vec2, device=dev),
            div_r=wp.zeros(n, float, device=dev),
            red_acc=wp.zeros(slots, float, device=dev), red_visc=wp.zeros(slots, float, device=dev),
            red_vel=wp.zeros(slots, float, device=dev),
            fail_info=wp.zeros((model.n_tanks, 4), wp.int32, device=dev),
            fail_vals=wp.zeros((model.n_tanks, 4), wp.float64, device=dev),
            block=wp.zeros(1, wp.int32, device=dev), running=wp.zeros(1, wp.int32, device=dev),
            torque_terms=wp.zeros(n, float, device=dev), torque=wp.zeros(max(model.n_bodies, 1), float, device=dev),
            key_bits=max(1, int(np.ceil(np.log2(total_cells + 1)))))


# ---------------------------------------------------------------- 1. sort
def sort_particles(model: Model, src: ParticleArrays, dst: ParticleArrays, ws: Workspace, state: State):
    """Cell keys of src, radix sort, gather src into dst in cell order, cell ranges of dst."""
    n, dev = model.n, model.device
    wp.launch(kn.compute_cell_keys, n, inputs=[src.pos, model.world, src.pid, model.grid_origin, model.params,
                                                ws.keys, ws.perm, ws.fail_info, ws.fail_vals, state.clock], device=dev)
    wp.utils.radix_sort_pairs(ws.keys, ws.perm, n, end_bit=ws.key_bits)
    wp.launch(kn.gather_state, n, inputs=[ws.perm, src.pos, src.vel, src.rho, src.pos0, src.vel0, src.rho0, src.pid,
                                           src.kind, src.mass, dst.pos, dst.vel, dst.rho, dst.pos0, dst.vel0, dst.rho0,
                                           dst.pid, dst.kind, dst.mass], device=dev)
    ws.cell_start.zero_()
    ws.cell_end.zero_()
    wp.launch(kn.find_cell_ranges, n, inputs=[ws.keys, n, ws.cell_start, ws.cell_end], device=dev)


# ---------------------------------------------------------------- 2. equation of state
def equation_of_state(model: Model, a: ParticleArrays, ws: Workspace):
    wp.launch(kf.particle_eos, model.n, inputs=[a.rho, a.mass, model.params, ws.press_term, ws.sound, ws.volume],
              device=model.device)


# ---------------------------------------------------------------- 3. density-diffusion gradient
def density_gradient(model: Model, a: ParticleArrays, ws: Workspace):
    """<grad rho>^L of the renormalised delta-SPH term; nothing for the other variants."""
    p = model.params
    if p.ddt_kind != DDT_RENORMALIZED:
        return
    wp.launch(kf.density_gradient_pass, model.n, inputs=[ws.keys, ws.cell_start, ws.cell_end, a.pos, a.rho, ws.volume,
                                                          a.kind, p, ws.grad_rho],
              device=model.device, block_dim=model.config.run.cuda_block_dim)


# ---------------------------------------------------------------- 4. forces (continuity, momentum, diffusion, shifting sums)
def forces(model: Model, a: ParticleArrays, ws: Workspace, with_shift_terms: bool, reduce_dt: bool):
    wp.launch(kf.force_pass, model.n, inputs=[ws.keys, ws.cell_start, ws.cell_end, a.pos, a.vel, a.rho, ws.volume, a.kind,
                                               ws.grad_rho, ws.press_term, ws.sound, model.params, int(with_shift_terms),
                                               int(reduce_dt), ws.drho_dt, ws.accel, ws.grad_c, ws.div_r, ws.red_acc,
                                               ws.red_visc, ws.red_vel],
              device=model.device, block_dim=model.config.run.cuda_block_dim)


# ---------------------------------------------------------------- 5. time step
def time_step(model: Model, state: State, ws: Workspace, a: ParticleArrays):
    """Each tank's dt from its own criteria (0 for a tank at its end time or failed)."""
    wp.launch(ki.compute_time_step, model.n_tanks, inputs=[model.params, ws.red_acc, ws.red_visc, ws.red_vel, state.clock,
                                                            ws.fail_info, ws.fail_vals, a.pid],
              device=model.device)


# ---------------------------------------------------------------- 6. bodies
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
    wp.launch(kb.sum_body_torque, model.n_bodies, inputs=[model.body_particles, ws.torque_terms, ws.torque],
              device=model.device)
    wp.launch(kb.hinge_update, model.n_bodies,
              inputs=[model.params, state.clock, model.bodies_per_tank, stage, control.motion_kind, model.body_inertia, model.body_mass,
                      model.body_cg, model.body_angle_limit, control.pto_damping, ws.torque, state.body_angle,
                      state.body_omega, state.body_angle0, state.body_omega0, state.body_torque, state.body_energy],
              device=model.device)


# ---------------------------------------------------------------- 7. integrate (shifting applied, checks)
def _body_poses(model: Model, state: State) -> ki.BodyPoses:
    poses = ki.BodyPoses()
    poses.body_of, poses.ref_pos, poses.pivot = model.body_of, model.ref_pos, model.body_pivot
    poses.disp, poses.angle = state.body_disp, state.body_angle
    poses.lin_vel, poses.omega = state.body_lin_vel, state.body_omega
    return poses


def predictor(model: Model, state: State, ws: Workspace, b: ParticleArrays):
    """Half step from t^n to t^n+1/2; the start-of-step values go to the *0 arrays."""
    wp.launch(ki.symplectic_predictor, model.n, inputs=[model.params, state.clock, b.kind, b.pid, model.world,
                                                         _body_poses(model, state), ws.drho_dt, ws.accel, b.pos, b.vel,
                                                         b.rho, b.pos0, b.vel0, b.rho0],
              device=model.device)


def corrector(model: Model, state: State, ws: Workspace, a: ParticleArrays):
    """Full step from t^n with the mid-step rates, shifting, checks."""
    wp.launch(ki.symplectic_corrector, model.n, inputs=[model.params, state.clock, a.kind, a.pid, model.world, model.bounds,
                                                         model.damping, _body_poses(model, state), ws.drho_dt, ws.accel,
                                                         ws.grad_c, ws.div_r, a.pos, a.vel, a.rho, a.pos0, a.vel0, a.rho0,
                                                         ws.fail_info, ws.fail_vals], device=model.device)


def verlet(model: Model, state: State, ws: Workspace, b: ParticleArrays):
    """Leapfrog (or Euler) update in the sorted buffer, shifting, checks."""
    wp.launch(ki.verlet_update, model.n, inputs=[model.params, state.clock, state.steps, b.kind, b.pid, model.world,
                                                  model.bounds, model.damping, _body_poses(model, state), ws.drho_dt,
                                                  ws.accel, ws.grad_c, ws.div_r, b.pos, b.vel, b.rho, b.vel0, b.rho0,
                                                  ws.fail_info, ws.fail_vals],
              device=model.device)


# ---------------------------------------------------------------- 8. clock
def advance_clock(model: Model, state: State):
    wp.launch(ki.advance_clock, model.n_tanks, inputs=[state.clock, state.steps], device=model.device)


# ---------------------------------------------------------------- the steps
def rates(model: Model, state: State, ws: Workspace, src: ParticleArrays, dst: ParticleArrays,
          with_shift_terms: bool, reduce_dt: bool):
    """Phases 1-4 of a stage: sort src into dst, then the EOS, the density gradient and the forces on dst."""
    sort_particles(model, src, dst, ws, state)
    equation_of_state(model, dst, ws)
    density_gradient(model, dst, ws)
    forces(model, dst, ws, with_shift_terms=with_shift_terms, reduce_dt=reduce_dt)


def step_symplectic(model: Model, state: State, control: Control, ws: Workspace):
    a, b = state.particles, ws.alt
    # Predictor: forces at t^n, time step from them, half step to t^n+1/2.
    rates(model, state, ws, a, b, with_shift_terms=False, reduce_dt=True)
    time_step(model, state, ws, b)
    bodies(model, state, control, ws, b, 0.5, kb.STAGE_PREDICT)
    predictor(model, state, ws, b)
    # Corrector: forces at t^n+1/2 (with shifting sums), full step to t^n+1 from t^n.
    rates(model, state, ws, b, a, with_shift_terms=True, reduce_dt=False)
    bodies(model, state, control, ws, a, 1.0, kb.STAGE_CORRECT)
    corrector(model, state, ws, a)
    advance_clock(model, state)


def step_verlet(model: Model, state: State, control: Control, ws: Workspace):
    a, b = state.particles, ws.alt
    # Forces at t^n, time step, leapfrog (or Euler) update in the sorted buffer, copied back.
    rates(model, state, ws, a, b, with_shift_terms=True, reduce_dt=True)
    time_step(model, state, ws, b)
    bodies(model, state, control, ws, b, 1.0, kb.STAGE_EULER)
    verlet(model, state, ws, b)
    a.assign_from(b)
    advance_clock(model, state)


STEPPERS = {"symplectic": step_symplectic, "verlet": step_verlet}
