"""Run configuration: a typed schema, YAML loading with field-level validation, dotted overrides.

Every config field is declared once here, with its type, unit, default, bounds and meaning. The
same declarations drive validation (unknown keys, wrong types, out-of-range values all raise a
:class:`ConfigError` naming the dotted field) and the reference table in ``docs/config.md``
(``python -m solver.config`` prints it).
"""

from __future__ import annotations

import dataclasses
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import yaml

from .errors import ConfigError

# Water and gravity of the defaults (sph.rho0_kg_m3, sph.gravity_m_s2); the linear theory's reference values.
RHO0_KG_M3 = 1000.0
GRAVITY_M_S2 = 9.81


def spec(default, unit: str = "-", doc: str = "", *, gt=None, ge=None, le=None, lt=None):
    """A config field: default value plus unit, meaning and numeric bounds for validation."""
    meta = {"unit": unit, "doc": doc, "gt": gt, "ge": ge, "le": le, "lt": lt}
    if isinstance(default, (list, dict)):
        return field(default_factory=lambda: type(default)(default), metadata=meta)
    return field(default=default, metadata=meta)


@dataclass
class TankConfig:
    length_m: float = spec(1.0, "m", "inner length of the tank (wall face to wall face)", gt=0)
    height_m: float = spec(0.6, "m", "height of the side walls; particles above it have left the domain (a wave scene raises it to the still water plus 4 wave heights: solver.flume.wave_scene.WALL_FREEBOARD_WAVE_HEIGHTS)", gt=0)
    water_depth_m: float = spec(0.3, "m", "still-water depth (dam break: column height)", gt=0)
    water_length_m: float | None = spec(None, "m", "length of the water body from the left wall; null = the whole tank", gt=0)
    x0_m: float = spec(0.0, "m", "x of the left wall face (tests position precision far from the origin)")
    wall_layers: int | None = spec(None, "-", "boundary particle layers; null = enough to cover the kernel support", ge=1, le=12)


@dataclass
class ShiftingConfig:
    enabled: bool = spec(True, "-", "particle shifting (Lind et al. 2012, DualSPHysics form)")
    coefficient: float = spec(-2.0, "-", "A in dr = A h |v| dt grad(C); negative pushes particles down the concentration gradient", lt=0)
    free_surface_threshold: float = spec(1.5, "-", "particles with div(r) below this are treated as free surface and not shifted; 1.9 also leaves the band just below the surface unshifted, which halves the standing wave's loss (configs/paper uses 1.9: benchmarks/RESULTS.md)", gt=0, lt=2)


@dataclass
class SphConfig:
    dp: float = spec(0.01, "m", "initial particle spacing", gt=0)
    coef_h: float = spec(1.3, "-", "smoothing length h = coef_h * sqrt(2) * dp (1.2 lets a square lattice rearrange in "
                         "still water; 1.6, with extrapolated walls and shifting threshold 1.9, puts the standing wave's "
                         "period within 0.12 % of theory; configs/paper uses 1.6: benchmarks/RESULTS.md)", ge=0.8, le=2.0)
    coef_sound: float = spec(10.0, "-", "c0 = coef_sound * sqrt(g * water_depth_m)", gt=0)
    rho0_kg_m3: float = spec(RHO0_KG_M3, "kg/m^3", "reference density", gt=0)
    gravity_m_s2: float = spec(GRAVITY_M_S2, "m/s^2", "gravitational acceleration (acts along -z)", ge=0)
    alpha_visc: float = spec(0.01, "-", "Monaghan artificial viscosity coefficient (configs/paper uses 0: the waves lose less and the flap converges sooner, benchmarks/RESULTS.md)", ge=0)
    visco_bound_factor: float = spec(1.0, "-", "multiplies the artificial viscosity between fluid and boundary particles (DualSPHysics' ViscoBoundFactor; 0 = no viscous friction from walls, bed and bodies)", ge=0)
    boundary_density: Literal["continuity", "extrapolated"] = spec(
        "continuity", "-",
        "density (so pressure) of the boundary particles: continuity = DBC (Crespo et al. 2007, as DualSPHysics), "
        "by the continuity equation from the fluid around them; extrapolated = the tank's fixed walls and bed at every "
        "stage from the pressure of the fluid around them plus the hydrostatic difference (Adami et al. 2012), which "
        "frees the contact line at a wall (benchmarks/RESULTS.md); the paddle and the flaps keep DBC")
    density_diffusion: Literal["renormalized", "fourtakas", "molteni", "none"] = spec(
        "renormalized", "-",
        "delta-SPH term: renormalized = paper eqs. (9)-(11) (Antuono 2010 / Marrone 2011); "
        "fourtakas = Fourtakas 2019 (hydrostatic part removed, no gradient pass); molteni = Molteni-Colagrossi 2009; none")
    delta: float = spec(0.1, "-", "density diffusion coefficient", ge=0, le=1)
    density_gradient: Literal["separate_pass", "in_force_pass"] = spec(
        "separate_pass", "-",
        "renormalized delta-SPH only, where its density gradient is summed: separate_pass = by a pass of its own "
        "before the first force pass (both stages at t^n); in_force_pass = by the step's first force pass, at t^n, "
        "for the second (that first pass uses the previous step's gradient): one neighbour pass fewer a step, "
        "1.25-1.4x on the CPU, its accuracy not yet checked on the converged flap case (benchmarks/RESULTS.md)")
    cfl: float = spec(0.2, "-", "CFL number of the DualSPHysics time-step criteria (above the range checked in benchmarks/RESULTS.md, \"CFL\", a run warns: solver.core.constants.CFL_CHECKED_MAX, CFL_CHECKED_MAX_FLAPS with flaps)", gt=0)
    integrator: Literal["symplectic", "verlet"] = spec("symplectic", "-", "time integration scheme")
    verlet_euler_every: int = spec(40, "steps", "Verlet: an Euler step every this many steps", ge=1)
    shifting: ShiftingConfig = field(default_factory=ShiftingConfig)


@dataclass
class PaddleConfig:
    kind: Literal["none", "piston", "flap"] = spec("none", "-", "left wall with prescribed motion: piston (translates in x) or flap (rotates about a hinge)")
    amplitude: float = spec(0.0, "m or rad", "motion amplitude: piston displacement (m) or flap angle (rad)", ge=0)
    period_s: float = spec(1.0, "s", "motion period", gt=0)
    phase_rad: float = spec(0.0, "rad", "phase of the sine")
    ramp_s: float = spec(0.0, "s", "duration of the smooth start ramp", ge=0)
    hinge_z_m: float = spec(0.0, "m", "flap hinge height above the bed", ge=0)
    hinge_seal: bool = spec(False, "-", "flap paddle hinged on the bed: it also owns the bed's half-disc below the hinge (radius 2 dp), so tipping forward opens no wedge under its back that fluid can reach (with sph.boundary_density = extrapolated the fluid left through the bed there: benchmarks/RESULTS.md); false = the layout of the runs recorded before it")


@dataclass
class WavesConfig:
    kind: Literal["regular", "jonswap"] = spec("regular", "-", "regular waves, or an irregular JONSWAP sea (linear, random phases)")
    height_m: float = spec(0.1, "m", "target wave height H at the structure position (JONSWAP: significant height Hm0)", gt=0)
    period_s: float = spec(1.5, "s", "wave period T (JONSWAP: peak period Tp)", gt=0)
    gamma: float = spec(3.3, "-", "JONSWAP peak enhancement factor", ge=1, le=10)
    components: int = spec(64, "-", "JONSWAP: number of frequency components (0.5 to 2.5 fp)", ge=1, le=1024)
    seed: int = spec(0, "-", "JONSWAP: seed of the random phases (same seed, same sea)", ge=0)
    order: int = spec(2, "-", "generation order: 1 linear, 2 second-order (Schaffer 1996, piston or flap; regular waves)", ge=1, le=2)
    second_order_scale: float = spec(1.0, "-", "multiplies the 2 omega paddle correction of order 2 (1 = theory; see benchmarks/RESULTS.md)", ge=0, le=3)
    generation_height_scale: float = spec(1.0, "-", "the paddle is designed for this times waves.height_m (first and second order together); `owsc calibrate` sets it so that the height measured at the structure position in the empty tank is the target", gt=0, le=3)
    paddle: Literal["flap", "piston"] = spec("flap", "-", "wavemaker at the left wall: flap hinged at the bed, or piston")
    ramp_periods: float = spec(2.0, "periods", "smooth start of the paddle motion", ge=0)
    sizing: Literal["sized", "experiment", "fixed"] = spec(
        "sized", "-", "tank length: sized = from the wavelength (structure distance + gap + damping zone); "
        "experiment = 16.7 m (Wei et al. 2016); fixed = tank.length_m as given")
    structure_distance_wavelengths: float = spec(2.0, "L", "paddle to the structure (measurement) position", gt=0)
    structure_to_damping_wavelengths: float = spec(1.0, "L", "structure position to the start of the damping zone", ge=0)
    damping_length_wavelengths: float = spec(1.5, "L", "length of the damping zone at the right end", ge=0)
    damping_strength_per_s: float = spec(10.0, "1/s", "velocity relaxation rate at the end of the damping zone (quadratic ramp into it)", ge=0)
    height_over_dp: float | None = spec(None, "-", "if set, dp = H / height_over_dp (overrides sph.dp)", gt=0)
    min_depth_over_dp: float = spec(10.0, "-", "dp is reduced if the depth would hold fewer particles than this", gt=0)
    gauges_x_m: list[float] | None = spec(None, "m", "wave gauge positions from the paddle; null = the structure position plus a 3-gauge reflection array before the damping zone")


FLAP_SHAPES = ("rectangular", "cylindrical", "elliptical", "diamond")


@dataclass
class FlapsConfig:
    """Hinged OWSC flaps (paper Table 3). All per metre of flap width (2D)."""

    count: int = spec(0, "-", "number of flaps (0 = empty wave tank)", ge=0, le=16)
    shape: Literal["rectangular", "cylindrical", "elliptical", "diamond"] = spec(
        "rectangular", "-", "cross-section of the moving part (see docs/flaps.md)")
    x_m: list[float] | None = spec(None, "m", "hinge x of each flap from the paddle; null = the first at the structure position, the rest spacing_wavelengths apart", gt=0)
    spacing_wavelengths: float = spec(1.0, "L", "distance between neighbouring flaps (paper: 0.68, 1.0, 1.35)", gt=0)
    hinge_height_m: float = spec(0.135, "m", "hinge height above the bed; a fixed base fills the bed to the hinge", gt=0)
    length_m: float = spec(0.31, "m", "hinge to the top of the flap", gt=0)
    thickness_m: float = spec(0.0875, "m", "thickness R of the rectangular, cylindrical and diamond flaps", gt=0)
    ellipse_axis_m: float = spec(0.1, "m", "horizontal axis D of the elliptical flap", gt=0)
    inertia_hinge_kg_m2: float | None = spec(None, "kg m^2/m", "moment of inertia about the hinge; null = the paper's Table 3 value of the shape", gt=0)
    inertia_centre_kg_m2: float | None = spec(None, "kg m^2/m", "moment of inertia about the centre of mass; null = Table 3 (with the hinge value it fixes the mass)", gt=0)
    mass_kg: float | None = spec(None, "kg/m", "flap mass; null = (I_hinge - I_centre) / (length/2)^2, centre of mass at half the length", gt=0)
    angle_limit_rad: float | None = spec(None, "rad", "end stops at +/- this angle (inelastic); null = none", gt=0, lt=1.5)
    hinge_seal: bool = spec(True, "-", "the moving part owns the half-disc of the base round the hinge (rectangular flap), so turning opens no gap that traps fluid (docs/flaps.md); false = the layout of the runs recorded before it")
    initial_angle_rad: float = spec(0.0, "rad", "angle of every flap at t = 0, fluid at rest around it (free-decay release)", ge=-0.5, le=0.5)
    initial_omega_rad_s: float = spec(0.0, "rad/s", "rate of every flap at t = 0")


@dataclass
class StandingWaveConfig:
    """The closed-tank standing wave of ``case: standing_wave`` (the whole tank filled to tank.water_depth_m)."""

    mode: int = spec(1, "-", "half wavelengths across the tank (k = mode pi / tank.length_m)", ge=1, le=8)
    amplitude_m: float = spec(0.005, "m", "amplitude a of eta = a cos(k x) sin(omega t); keep k a small (linear theory)", gt=0)


@dataclass
class PtoConfig:
    damping: list[float] = spec([20.0], "N m s/rad per m", "linear PTO damping nu of each flap (one value applies to all)")


@dataclass
class ChecksConfig:
    max_density_deviation: float = spec(0.1, "-", "fluid density outside rho0*(1 +/- this) stops the run as diverged", gt=0, lt=1)
    min_dt_fraction: float = spec(0.05, "-", "a time step below this fraction of the initial acoustic step stops the run", gt=0, lt=1)
    wall_tolerance_dp: float = spec(1.0, "dp", "fluid this far behind a wall face has passed through it", gt=0)
    max_excluded_fraction: float = spec(0.0, "-", "fluid particles whose density leaves the band or that rise above the walls are excluded (frozen, out of every sum, as DualSPHysics' RhopOut does) while a tank has excluded at most this fraction of its fluid; one more stops the run as diverged. 0 = none: the first such particle stops the run", ge=0, lt=1)


@dataclass
class SettlingConfig:
    duration_s: float = spec(0.0, "s", "initial settling phase with velocity damping (0 = none); measurements of still-water cases start after it", ge=0)
    relax_time_s: float = spec(0.05, "s", "velocity relaxation time during settling: dv/dt = ... - v / relax_time_s", gt=0)


@dataclass
class RunConfig:
    duration_s: float = spec(1.0, "s", "simulated time", gt=0)
    output_interval_s: float = spec(0.05, "s", "interval of time-series samples", gt=0)
    tanks: int = spec(1, "-", "independent copies of the tank in one model (one launch advances all)", ge=1)
    block_steps: int = spec(32, "steps", "steps launched (and on CUDA captured in one graph) between host checks", ge=1, le=10000)
    progress: bool = spec(True, "-", "show a progress bar")
    vtk_interval_s: float = spec(0.0, "s", "write vtk/particles_NNNNN.vtk (ParaView) at sample times this far apart; 0 = none", ge=0)
    vtk_times_s: list[float] | None = spec(None, "s", "also write vtk/particles_tT.vtk at exactly these times (no extra time-series rows)", ge=0)
    checkpoint_every_s: float = spec(120.0, "s wall", "write checkpoint.npz this often (wall-clock) so `owsc run --resume DIR` can continue; 0 = never", ge=0)
    cuda_block_dim: int = spec(256, "threads", "CUDA block size of the two neighbour passes (a tuning knob; no effect on results)", ge=32, le=1024)
    cpu_threads: int = spec(0, "threads", "CPU only: threads the neighbour passes are split over (0 = every core "
                            "this process may use; results are bit for bit the same for any count)", ge=0, le=256)
    cells_per_support: int = spec(2, "-", "neighbour cells across the kernel support 2h: 2 = cells of h, 5 x 5 searched (fewer candidates: 1.2-1.3x faster on an H100, benchmarks/RESULTS.md); 1 = cells of 2h, 3 x 3; a speed knob, results equal to rounding", ge=1, le=3)


@dataclass
class Config:
    case: Literal["hydrostatic", "dam_break", "waves", "free_decay", "standing_wave"] = spec(
        "hydrostatic", "-", "scene and its diagnostics (free_decay: still water, kicked flaps at flaps.x_m; "
        "standing_wave: a closed tank started from a linear standing wave's velocity field)")
    tank: TankConfig = field(default_factory=TankConfig)
    sph: SphConfig = field(default_factory=SphConfig)
    paddle: PaddleConfig = field(default_factory=PaddleConfig)
    waves: WavesConfig = field(default_factory=WavesConfig)
    flaps: FlapsConfig = field(default_factory=FlapsConfig)
    pto: PtoConfig = field(default_factory=PtoConfig)
    standing_wave: StandingWaveConfig = field(default_factory=StandingWaveConfig)
    checks: ChecksConfig = field(default_factory=ChecksConfig)
    settling: SettlingConfig = field(default_factory=SettlingConfig)
    run: RunConfig = field(default_factory=RunConfig)

    def validate(self, given: frozenset[str] = frozenset(), latest: frozenset[str] = frozenset()) -> "Config":
        """Checks that span several fields. ``given``: the dotted fields the user set, ``latest``: those
        set last (``--set``); a check between two fields names the one set last, else the one given."""
        def clash(first: str, second: str, message: str):
            """ConfigError for two fields that do not fit together, naming the one the user set last."""
            for pool in (latest, given):
                if (first in pool) != (second in pool):
                    return ConfigError(first if first in pool else second, message)
            return ConfigError(first, message)

        t = self.tank
        if t.water_depth_m > t.height_m:
            raise clash("tank.water_depth_m", "tank.height_m", f"water depth tank.water_depth_m={t.water_depth_m} m "
                                                               f"exceeds the wall height tank.height_m={t.height_m} m")
        if t.water_length_m is not None and t.water_length_m > t.length_m:
            raise clash("tank.water_length_m", "tank.length_m",
                        f"tank.water_length_m={t.water_length_m} m exceeds tank.length_m={t.length_m} m")
        dp = self.sph.dp
        spans = [("tank.water_depth_m", t.water_depth_m)]
        if self.case != "waves" or self.waves.sizing == "fixed":  # otherwise the waves size the tank
            spans.insert(0, ("tank.length_m", t.length_m))
        for name, value in spans:
            if value < 4 * dp:
                raise clash(name, "sph.dp", f"{name}={value} m holds fewer than 4 particle spacings of sph.dp={dp} m")
        r = self.run
        if r.output_interval_s > r.duration_s:
            raise clash("run.output_interval_s", "run.duration_s",
                        f"run.output_interval_s={r.output_interval_s} s exceeds run.duration_s={r.duration_s} s")
        if self.settling.duration_s >= r.duration_s:
            raise clash("settling.duration_s", "run.duration_s", f"settling.duration_s={self.settling.duration_s} s "
                                                                 f"leaves nothing of run.duration_s={r.duration_s} s")
        f = self.flaps
        if self.case == "standing_wave":
            if self.paddle.kind != "none":
                raise ConfigError("paddle.kind", "case standing_wave is a closed tank: set paddle.kind=none")
            if self.tank.water_length_m is not None or f.count:
                raise ConfigError("tank.water_length_m" if self.tank.water_length_m is not None else "flaps.count",
                                  "case standing_wave fills the whole tank and has no flaps")
        if self.case == "free_decay" and (f.count == 0 or f.x_m is None):
            raise ConfigError("flaps.x_m", "case free_decay needs flaps.count >= 1 and their positions flaps.x_m")
        if f.count and f.x_m is None and self.case != "waves":
            raise ConfigError("flaps.x_m", f"case {self.case} needs the flap positions flaps.x_m "
                                           "(only case waves places flaps at the structure position)")
        if any(v < 0 for v in self.pto.damping):
            raise ConfigError("pto.damping", f"dampings must be >= 0 N m s/rad, got {self.pto.damping}")
        if f.count and len(self.pto.damping) not in (1, f.count):
            raise ConfigError("pto.damping", f"give one damping or one per flap ({f.count}), got {len(self.pto.damping)}")
        if f.count and f.x_m is not None and len(f.x_m) != f.count:
            raise ConfigError("flaps.x_m", f"{len(f.x_m)} positions for flaps.count={f.count}")
        if f.count and (f.inertia_hinge_kg_m2 is None) != (f.inertia_centre_kg_m2 is None):
            raise ConfigError("flaps.inertia_centre_kg_m2", "give both inertias (hinge and centre) or neither")
        if f.count and f.inertia_hinge_kg_m2 is not None and f.mass_kg is None and f.inertia_hinge_kg_m2 <= f.inertia_centre_kg_m2:
            raise ConfigError("flaps.inertia_hinge_kg_m2", "must exceed inertia_centre_kg_m2 (parallel-axis theorem)")
        if self.paddle.kind == "flap" and self.paddle.hinge_z_m >= t.height_m:
            raise ConfigError("paddle.hinge_z_m", "hinge lies above the tank walls")
        paddle = self.waves.paddle if self.case == "waves" else self.paddle.kind  # a wave scene sets paddle.kind
        if self.paddle.hinge_seal and paddle != "flap":
            raise ConfigError("paddle.hinge_seal", f"the seal is part of a flap paddle; this scene's paddle is {paddle!r}")
        if self.paddle.hinge_seal and self.paddle.hinge_z_m > 0:
            raise ConfigError("paddle.hinge_seal", "the seal is a half-disc of the bed: it needs a paddle hinged on the "
                                                   f"bed (paddle.hinge_z_m = 0, not {self.paddle.hinge_z_m:g})")
        return self

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


# ----------------------------------------------------------------------------------------------
# Generic loading and validation


def _type_name(tp) -> str:
    origin = typing.get_origin(tp)
    if origin is Literal:
        return " / ".join(str(a) for a in typing.get_args(tp))
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        return _type_name(args[0]) + " or null"
    if origin is list:
        return f"list of {_type_name(typing.get_args(tp)[0])}"
    return getattr(tp, "__name__", str(tp))


def _coerce(value: Any, tp, path: str, meta: dict):
    origin = typing.get_origin(tp)
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        args = typing.get_args(tp)
        if value is None and type(None) in args:
            return None
        tp = next(a for a in args if a is not type(None))
        origin = typing.get_origin(tp)
    if origin is Literal:
        choices = typing.get_args(tp)
        if value not in choices:
            raise ConfigError(path, f"must be one of {list(choices)}, got {value!r}")
        return value
    if origin is list:
        (item_tp,) = typing.get_args(tp)
        if item_tp in (int, float) and not isinstance(value, (list, bool)):
            value = [value]  # a single number stands for a one-item list (e.g. --set pto.damping=40)
        if not isinstance(value, list):
            raise ConfigError(path, f"must be a list, got {value!r}")
        return [_coerce(v, item_tp, f"{path}[{i}]", meta) for i, v in enumerate(value)]
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, dict):
            raise ConfigError(path, f"must be a mapping, got {type(value).__name__}")
        return _build(tp, value, path)
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(path, f"must be true or false, got {value!r}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(path, f"must be an integer, got {value!r}")
    elif tp is float:
        if isinstance(value, str):  # PyYAML reads exponents without a dot (40e-3) as strings
            try:
                value = float(value)
            except ValueError:
                pass
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(path, f"must be a number, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise ConfigError(path, f"must be finite, got {value!r}")
    elif tp is str:
        if not isinstance(value, str):
            raise ConfigError(path, f"must be a string, got {value!r}")
    for key, test, word in (("gt", lambda v, b: v > b, ">"), ("ge", lambda v, b: v >= b, ">="),
                            ("lt", lambda v, b: v < b, "<"), ("le", lambda v, b: v <= b, "<=")):
        bound = meta.get(key)
        if bound is not None and not test(value, bound):
            raise ConfigError(path, f"must be {word} {bound}, got {value!r}")
    return value


def _build(cls, data: dict, prefix: str = ""):
    fields = {f.name: f for f in dataclasses.fields(cls)}
    hints = typing.get_type_hints(cls)
    for key in data:
        if key not in fields:
            where = f"{prefix}.{key}" if prefix else str(key)
            raise ConfigError(where, f"unknown key (known keys here: {', '.join(fields)})")
    kwargs = {}
    for name, f in fields.items():
        if name in data:
            path = f"{prefix}.{name}" if prefix else name
            kwargs[name] = _coerce(data[name], hints[name], path, dict(f.metadata))
    return cls(**kwargs)


def _leaf_paths(data: dict, prefix: str = "") -> set[str]:
    out = set()
    for key, value in data.items():
        path = f"{prefix}{key}"
        out |= _leaf_paths(value, path + ".") if isinstance(value, dict) else {path}
    return out


def config_from_dict(data: dict | None, latest: frozenset[str] = frozenset()) -> Config:
    """Validated :class:`Config` from a plain mapping (as parsed from YAML); ``latest``: the dotted
    keys of the overrides in it (errors between fields blame those first)."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError("<root>", "a config must be a mapping of sections")
    return _build(Config, data).validate(frozenset(_leaf_paths(data)), latest)


def parse_override(text: str) -> tuple[str, Any]:
    """``KEY=VALUE`` with the value parsed as a YAML scalar or flow list."""
    if "=" not in text:
        raise ConfigError(text, "an override must look like KEY=VALUE, e.g. sph.dp=0.01")
    key, raw = text.split("=", 1)
    key = key.strip()
    if not key:
        raise ConfigError(text, "empty key in override")
    try:
        value = yaml.safe_load(raw) if raw.strip() else None
    except yaml.YAMLError as exc:
        raise ConfigError(key, f"cannot parse value {raw!r}: {exc}") from None
    return key, value


def apply_overrides(data: dict, overrides: list[str]) -> dict:
    """Returns a copy of ``data`` with each ``dotted.key=value`` override set."""
    import copy

    out = copy.deepcopy(data) if data else {}
    for text in overrides:
        key, value = parse_override(text)
        node = out
        parts = key.split(".")
        for part in parts[:-1]:
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise ConfigError(key, f"{part!r} is not a section")
            node = child
        node[parts[-1]] = value
    return out


def load_config(path: str | Path | None = None, overrides: list[str] | None = None) -> Config:
    """Loads a YAML config, applies ``--set`` overrides and validates the result."""
    data: dict = {}
    if path is not None:
        path = Path(path)
        if not path.is_file():
            raise ConfigError(str(path), "config file not found")
        try:
            data = yaml.safe_load(path.read_text())
        except yaml.YAMLError as exc:
            raise ConfigError(str(path), f"invalid YAML: {exc}") from None
        if data is None or data == {}:  # would run the default case unasked
            raise ConfigError(str(path), "the config file is empty; it needs at least its case "
                                         "(e.g. 'case: hydrostatic', see configs/validation/)")
    data = apply_overrides(data, overrides or [])
    return config_from_dict(data, frozenset(parse_override(o)[0] for o in overrides or []))


def reference_table() -> str:
    """Markdown table of every config key: key, type, unit, default, meaning."""
    rows = ["| key | type | unit | default | meaning |", "|---|---|---|---|---|"]

    def walk(cls, prefix):
        hints = typing.get_type_hints(cls)
        for f in dataclasses.fields(cls):
            tp = hints[f.name]
            key = f"{prefix}{f.name}"
            if dataclasses.is_dataclass(tp):
                walk(tp, key + ".")
                continue
            default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
            default = "null" if default is None else yaml.safe_dump(default, default_flow_style=True).strip().removesuffix("...").strip()
            m = f.metadata
            rows.append(f"| `{key}` | {_type_name(tp)} | {m.get('unit', '-')} | {default} | {m.get('doc', '')} |")

    walk(Config, "")
    return "\n".join(rows)


if __name__ == "__main__":
    print(reference_table())
