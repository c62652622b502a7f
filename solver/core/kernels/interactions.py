"""Particle interaction passes: the renormalised density gradient and the force pass.

Both gather: each thread owns one particle and loops over its neighbours, writing only its own
results (no atomics on particle data). The force pass can also sum the renormalised gradient
(``with_gradient``), exactly as the gradient pass does, so a step needs no separate gradient pass
(sph.density_gradient, solver.core.step).
"""

import warp as wp

from ..constants import EOS_GAMMA_F, KIND_EXCLUDED, KIND_FLUID, KIND_HINGED, KIND_WALL
from .common import (DDT_FOURTAKAS, DDT_NONE, DDT_RENORMALIZED, EOS_PRESS, EOS_RHO, EOS_SOUND, EOS_VOLUME,
                     REDUCE_SLOTS, SphParams, eos_density, eos_values, rel_pos, wendland_grad_factor, wendland_w)
from .neighbours import cell_of_key, neighbour_row

# The neighbour passes are arithmetic-bound; approximate division and sqrt are accurate enough
# (a few ulp) for SPH sums and markedly cheaper on the GPU.
wp.set_module_options({"fast_math": True})


# ---------------------------------------------------------------- the physics terms of one pair (i, j)
# gw = grad_i W_ij = r_ij f (f from wendland_grad_factor), v_ij = v_i - v_j, V_j = m_j / rho_j. The
# force pass sums them over the neighbours; change a term here and every pass that uses it follows.

@wp.func
def continuity_term(mj: float, vij: wp.vec2, gw: wp.vec2) -> float:
    """Continuity (eq. 9): m_j v_ij . grad_i W_ij, summed into d rho_i / dt."""
    return mj * wp.dot(vij, gw)


@wp.func
def artificial_viscosity(vr: float, dot_rr2: float, ci: float, cj: float, rhoi: float, rhoj: float,
                         alpha: float, p: SphParams) -> float:
    """Monaghan's Pi_ij (eq. 4): -alpha cbar mu / rhobar for approaching pairs (v_ij . r_ij < 0), else 0;
    dot_rr2 = v_ij . r_ij / (r^2 + eta^2), mu = h dot_rr2; alpha is p.alpha_visc between fluid
    particles, p.alpha_visc_bound between fluid and boundary."""
    pi_visc = float(0.0)
    if vr < 0.0:
        cbar = 0.5 * (ci + cj)
        mu = p.h * dot_rr2
        pi_visc = -alpha * cbar * mu / (0.5 * (rhoi + rhoj))
    return pi_visc


@wp.func
def momentum_term(gw: wp.vec2, mj: float, press_i: float, press_j: float, pi_visc: float) -> wp.vec2:
    """Momentum (eq. 2): m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij, subtracted from dv_i/dt."""
    return gw * (mj * (press_i + press_j + pi_visc))


@wp.func
def ddt_molteni(rhoi: float, rhoj: float, f: float) -> float:
    """psi_ij . grad_i W_ij of Molteni & Colagrossi (2009): 2 (rho_j - rho_i) r_ji / r^2 . gw = -2 (rho_j - rho_i) f."""
    return -2.0 * (rhoj - rhoi) * f


@wp.func
def ddt_fourtakas(rhoi: float, rhoj: float, f: float, rij: wp.vec2, p: SphParams) -> float:
    """Fourtakas et al. (2019): Molteni's term on the density difference less its hydrostatic part."""
    rh = 1.0 + p.ddt_gz * rij[1]
    drho_t = (rhoj - rhoi) - (p.rho0 * wp.pow(wp.max(rh, 0.0), 1.0 / EOS_GAMMA_F) - p.rho0)
    return -2.0 * drho_t * f


@wp.func
def ddt_renormalized(rhoi: float, rhoj: float, f: float, gw: wp.vec2, gri: wp.vec2, grj: wp.vec2) -> float:
    """Antuono et al. (2010), eq. (10): Molteni's term less the renormalised gradients' share."""
    return ddt_molteni(rhoi, rhoj, f) - wp.dot(gri + grj, gw)


@wp.func
def density_diffusion_term(rhoi: float, rhoj: float, f: float, rij: wp.vec2, gw: wp.vec2, gri: wp.vec2,
                           grad_rho: wp.array(dtype=wp.vec2), j: int, vol_j: float, p: SphParams) -> float:
    """delta h c0 psi_ij . grad_i W_ij V_j of the configured variant (fluid pairs), summed into d rho_i / dt."""
    psi_dot = float(0.0)
    if p.ddt_kind == DDT_FOURTAKAS:
        psi_dot = ddt_fourtakas(rhoi, rhoj, f, rij, p)
    elif p.ddt_kind == DDT_RENORMALIZED:
        psi_dot = ddt_renormalized(rhoi, rhoj, f, gw, gri, grad_rho[j])
    else:
        psi_dot = ddt_molteni(rhoi, rhoj, f)
    return p.ddt_coef * psi_dot * vol_j


@wp.func
def shifting_gradient_term(gw: wp.vec2, vol_j: float) -> wp.vec2:
    """Colour-function gradient of particle shifting: V_j grad_i W_ij."""
    return gw * vol_j


@wp.func
def shifting_divergence_term(r2: float, f: float, vol_j: float) -> float:
    """-(r_ij . grad_i W_ij) V_j (subtracted): div r, below which a particle is at the free surface."""
    return r2 * f * vol_j


@wp.func
def renormalization_term(rij: wp.vec2, gw: wp.vec2, vol_j: float) -> wp.mat22:
    """(r_j - r_i) (x) grad_i W V_j, summed into the renormalisation matrix L_i of eq. (11)."""
    return wp.outer(-rij, gw) * vol_j


@wp.func
def density_gradient_term(rhoi: float, rhoj: float, gw: wp.vec2, vol_j: float) -> wp.vec2:
    """(rho_j - rho_i) grad_i W V_j, summed into the unrenormalised density gradient of eq. (11)."""
    return gw * ((rhoj - rhoi) * vol_j)


@wp.func
def renormalized_gradient(m: wp.mat22, g: wp.vec2) -> wp.vec2:
    """<grad rho>^L = L^-1 g from the sums m = sum (r_j - r_i) (x) grad_i W V_j and g = sum (rho_j - rho_i)
    grad_i W V_j; renormalised only where the neighbourhood is well conditioned (not at isolated particles)."""
    if wp.abs(wp.determinant(m)) > 0.01:
        return wp.inverse(m) * g
    return g


@wp.kernel
def density_gradient_pass(first: int, keys: wp.array(dtype=wp.int32), cell_start: wp.array(dtype=wp.int32),
                          cell_end: wp.array(dtype=wp.int32), pos: wp.array(dtype=wp.vec2d),
                          eos: wp.array(dtype=wp.vec4), kind: wp.array(dtype=wp.int32), p: SphParams,
                          grad_rho: wp.array(dtype=wp.vec2)):
    """<grad rho>^L_i of eq. (11): kernel gradient renormalised by L_i, fluid neighbours only (particles
    from slot ``first`` on: solver.core.launch)."""
    i = first + wp.tid()
    if kind[i] != KIND_FLUID:
        grad_rho[i] = wp.vec2(0.0, 0.0)
        return
    xi = pos[i]
    rhoi = eos[i][EOS_RHO]
    m = wp.mat22(0.0, 0.0, 0.0, 0.0)
    g = wp.vec2(0.0, 0.0)
    c = cell_of_key(keys[i], p)
    for dz in range(-p.cell_reach, p.cell_reach + 1):
        rr = neighbour_row(c, dz, p, cell_start, cell_end)
        for j in range(rr[0], rr[1]):
            if j == i or kind[j] != KIND_FLUID:
                continue
            rij = rel_pos(xi, pos[j])
            r2 = wp.dot(rij, rij)
            f = wendland_grad_factor(r2, p)
            if f == 0.0:
                continue
            ej = eos[j]
            rhoj = ej[EOS_RHO]
            vj = ej[EOS_VOLUME]
            gw = rij * f
            m += renormalization_term(rij, gw, vj)
            g += density_gradient_term(rhoi, rhoj, gw, vj)
    grad_rho[i] = renormalized_gradient(m, g)


@wp.kernel
def wall_pressure_pass(first: int, keys: wp.array(dtype=wp.int32), cell_start: wp.array(dtype=wp.int32),
                       cell_end: wp.array(dtype=wp.int32), pos: wp.array(dtype=wp.vec2d), kind: wp.array(dtype=wp.int32),
                       mass: wp.array(dtype=float), p: SphParams, rho: wp.array(dtype=float),
                       eos: wp.array(dtype=wp.vec4)):
    """sph.boundary_density = extrapolated: a fixed wall particle's pressure from the fluid around it
    (Adami, Hu & Adams 2012, eq. 27, for a wall at rest), p_w = (sum_f p_f W_wf + g . sum_f rho_f r_wf W_wf)
    / sum_f W_wf with r_wf = x_w - x_f, held at p_w >= 0 so a wall never pulls on the fluid; a dry
    boundary particle (no fluid within 2h) is at rest density. Its density follows by the inverse EOS
    and its EOS record is rewritten; fluid records are only read, so boundary threads do not race.
    Particles from slot ``first`` on (solver.core.launch)."""
    i = first + wp.tid()
    if kind[i] != KIND_WALL:  # moving and hinged bodies keep DBC: their acceleration would belong in p_w
        return
    xi = pos[i]
    sum_w = float(0.0)
    sum_pw = float(0.0)
    sum_rw = wp.vec2(0.0, 0.0)
    c = cell_of_key(keys[i], p)
    for dz in range(-p.cell_reach, p.cell_reach + 1):
        rr = neighbour_row(c, dz, p, cell_start, cell_end)
        for j in range(rr[0], rr[1]):
            if kind[j] != KIND_FLUID:
                continue
            rij = rel_pos(xi, pos[j])
            r2 = wp.dot(rij, rij)
            if r2 >= p.support2:
                continue
            w = wendland_w(r2, p)
            ej = eos[j]
            rhoj = ej[EOS_RHO]
            sum_w += w
            sum_pw += ej[EOS_PRESS] * rhoj * rhoj * w
            sum_rw += rij * (rhoj * w)
    press = float(0.0)
    if sum_w > 0.0:
        press = wp.max((sum_pw + wp.dot(p.gravity, sum_rw)) / sum_w, 0.0)
    r = eos_density(press, p)
    rho[i] = r
    eos_values(i, r, mass[i], p, eos)


def make_force_pass(with_shift_terms: bool, reduce_dt: bool, with_gradient: bool):
    """The force pass with its options fixed at compile time (FORCE_PASSES holds the five in use), so a
    pass carries no registers or branches for sums it does not make."""

    def force_pass(first: int, slot_base: int, slot_count: int,
                   keys: wp.array(dtype=wp.int32), cell_start: wp.array(dtype=wp.int32),
                   cell_end: wp.array(dtype=wp.int32), pos: wp.array(dtype=wp.vec2d),
                   vel: wp.array(dtype=wp.vec2), eos: wp.array(dtype=wp.vec4),
                   kind: wp.array(dtype=wp.int32), grad_rho: wp.array(dtype=wp.vec2), p: SphParams,
                   grad_rho_out: wp.array(dtype=wp.vec2),
                   drho_dt: wp.array(dtype=float), accel: wp.array(dtype=wp.vec2),
                   grad_c: wp.array(dtype=wp.vec2), div_r: wp.array(dtype=float),
                   red_acc: wp.array(dtype=float), red_visc: wp.array(dtype=float), red_vel: wp.array(dtype=float)):
        """Continuity (eq. 9 with delta-SPH), momentum (eq. 2 with eq. 4 viscosity) and shifting sums.

        Fluid particles see every neighbour; boundary particles take only the continuity term from
        fluid neighbours (DBC), except fixed walls whose pressure wall_pressure_pass sets (sph.boundary_density
        = extrapolated): they sum nothing and their density rate is 0.
        Density diffusion acts between fluid pairs. Particles of hinged bodies also take the momentum
        terms from fluid neighbours: m a is then the fluid's force on that particle. The diffusion term
        reads the gradients ``grad_rho``; ``with_gradient`` also writes each particle's renormalised
        gradient at these positions into ``grad_rho_out`` (a different array); ``with_shift_terms``
        sums the shifting terms, ``reduce_dt`` records the time-step criteria in the tank's slots
        slot_base + (i - first) % slot_count (a split CPU launch gives each chunk slots of its own:
        solver.core.launch).
        """
        i = first + wp.tid()
        xi = pos[i]
        vi = vel[i]
        ei = eos[i]
        rhoi = ei[EOS_RHO]
        ki = kind[i]
        is_fluid = ki == KIND_FLUID
        takes_force = is_fluid or ki == KIND_HINGED
        ci = ei[EOS_SOUND]
        pri = ei[EOS_PRESS]
        gri = grad_rho[i]

        drho = float(0.0)
        acc = wp.vec2(0.0, 0.0)
        gc = wp.vec2(0.0, 0.0)
        divr = float(0.0)
        visc_max = float(0.0)
        sum_gradient = is_fluid and p.ddt_kind == DDT_RENORMALIZED
        grad_m = wp.mat22(0.0, 0.0, 0.0, 0.0)
        grad_g = wp.vec2(0.0, 0.0)

        c = cell_of_key(keys[i], p)
        reach = p.cell_reach
        if (ki == KIND_WALL and p.walls_extrapolated != 0) or ki == KIND_EXCLUDED:
            reach = -1  # no rows: the wall's density is not summed here; an excluded particle sums nothing
        for dz in range(-reach, reach + 1):
            rr = neighbour_row(c, dz, p, cell_start, cell_end)
            for j in range(rr[0], rr[1]):
                if j == i:
                    continue
                kj = kind[j]
                j_fluid = kj == KIND_FLUID
                if (not is_fluid and not j_fluid) or kj == KIND_EXCLUDED:
                    continue
                rij = rel_pos(xi, pos[j])
                r2 = wp.dot(rij, rij)
                f = wendland_grad_factor(r2, p)
                if f == 0.0:
                    continue
                gw = rij * f
                vij = vi - vel[j]
                ej = eos[j]
                rhoj = ej[EOS_RHO]
                vol_j = ej[EOS_VOLUME]
                mj = vol_j * rhoj
                drho += continuity_term(mj, vij, gw)
                if not takes_force:
                    continue
                vr = wp.dot(vij, rij)
                dot_rr2 = vr / (r2 + p.eta2)
                if wp.static(reduce_dt):
                    visc_max = wp.max(visc_max, wp.abs(dot_rr2))
                alpha = p.alpha_visc_bound
                if is_fluid and j_fluid:
                    alpha = p.alpha_visc
                acc -= momentum_term(gw, mj, pri, ej[EOS_PRESS],
                                     artificial_viscosity(vr, dot_rr2, ci, ej[EOS_SOUND], rhoi, rhoj, alpha, p))
                if is_fluid and j_fluid and p.ddt_kind != DDT_NONE:
                    drho += density_diffusion_term(rhoi, rhoj, f, rij, gw, gri, grad_rho, j, vol_j, p)
                    if wp.static(with_gradient):
                        if sum_gradient:  # the terms of density_gradient_pass, in the same order
                            grad_m += renormalization_term(rij, gw, vol_j)
                            grad_g += density_gradient_term(rhoi, rhoj, gw, vol_j)
                if wp.static(with_shift_terms):
                    if is_fluid:
                        gc += shifting_gradient_term(gw, vol_j)
                        divr -= shifting_divergence_term(r2, f, vol_j)
        drho_dt[i] = drho
        if is_fluid:
            acc += p.gravity
        if wp.static(reduce_dt):
            if is_fluid:
                slot = c[0] * REDUCE_SLOTS + slot_base + (i - first) % slot_count  # each tank's own slots: its own dt
                wp.atomic_max(red_acc, slot, wp.length(acc))
                wp.atomic_max(red_visc, slot, visc_max)
                wp.atomic_max(red_vel, slot, wp.length(vi))
        accel[i] = acc
        if wp.static(with_shift_terms):
            grad_c[i] = gc
            div_r[i] = divr
        if wp.static(with_gradient):
            if sum_gradient:
                grad_rho_out[i] = renormalized_gradient(grad_m, grad_g)
            else:
                grad_rho_out[i] = wp.vec2(0.0, 0.0)

    force_pass.__name__ = ("force_pass" + ("_shift" if with_shift_terms else "") + ("_dt" if reduce_dt else "")
                           + ("_gradient" if with_gradient else ""))
    force_pass.__qualname__ = force_pass.__name__
    return wp.Kernel(force_pass)


# (with_shift_terms, reduce_dt, with_gradient) -> kernel: the symplectic step's first pass (time step,
# and the gradient with in_force_pass) and its second (shifting sums); Verlet's one pass (both).
FORCE_PASSES = {flags: make_force_pass(*flags) for flags in
                [(False, True, False), (False, True, True), (True, False, False), (True, True, False), (True, True, True)]}
