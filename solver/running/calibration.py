"""Wave calibration: the paddle's design height scaled until the wave at the structure is the target.

A flume loses part of its wave between the paddle and the structure (numerical dissipation, the
paddle's transfer function at finite resolution), so a wave made for the target height H arrives
short of it and every capture factor against H carries that error twice over in the power. The
calibration runs the case's own tank *without its flaps* (same length, dp, paddle, duration; the
gauge at the structure position, where the first flap stands) and scales
``waves.generation_height_scale`` (first and second order together) by H / H_measured until the
measured height is within ``tolerance`` of H, for at most ``max_iterations`` runs:

    s_0 = 1, s_1 = H / H_0, then the secant through the last two runs,
    s_{k+1} = s_k + (H - H_k) (s_k - s_{k-1}) / (H_k - H_{k-1})  (the ratio again where that slope is not positive),

and keeps the run closest to H. Where the cache holds a converged calibration of a *sibling* tank (the same
empty tank but for its length: the layouts of one wave condition, whose first flap stands at the same
distance from the paddle and whose tanks differ only behind it), s_0 is that calibration's factor instead
of 1, so a layout that lands within tolerance at once takes one run instead of two. Each tank is still
measured in its own run; only the first guess is shared.

The measured height is the first harmonic at the structure gauge over the whole periods after the
wave's arrival (``wave_height_structure_m`` of the waves case; a JONSWAP sea: ``hm0_structure_m``).
The result is cached as JSON under CACHE/calibration/<key>.json, the key a hash of the empty tank's
resolved config without the scale, so every case of one wave condition, dp and tank shares it, and of
the solver's code (solver.core.fingerprint), so a changed scheme calibrates again. Each finished run is
recorded at once in CACHE/calibration/<key>.runs.json (removed with the result), so a calibration
stopped between or during its runs continues from the runs it had finished.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import re
import tempfile
from dataclasses import dataclass
from pathlib import Path

from ..config import ChecksConfig, Config, FlapsConfig, PtoConfig, RunConfig, WavesConfig
from ..core.fingerprint import physics_fingerprint
from ..errors import ConfigError
from ..flume.analysis import MIN_PERIODS_JONSWAP, MIN_PERIODS_REGULAR, arrival_time_s
from . import output

FORMAT = "solver.calibration/1"
KEY_HEX_DIGITS = 20  # a cache key: the first hex digits of the sha256 of what fixes the calibration
TOLERANCE = 0.02  # |measured / target - 1| a calibration converges to by default (owsc sweep --calibrate uses it)
# The scales the iteration may try: from 0.2 to the config's own cap on waves.generation_height_scale.
SCALE_RANGE = (0.2, next(f.metadata["le"] for f in dataclasses.fields(WavesConfig) if f.name == "generation_height_scale"))
# The run knobs that change how fast a run goes, not its wave: the calibration runs take the case's, and
# the cache key leaves them out (a calibration made on 16 threads serves a case on one).
SPEED_KNOBS = ("block_steps", "cuda_block_dim", "cpu_threads", "cells_per_support")


class CalibrationFailed(ValueError):
    """A calibration run diverged (``diverged``) or left nothing to measure."""

    def __init__(self, message: str, diverged: bool = False):
        super().__init__(message)
        self.diverged = diverged


@dataclass
class Calibration:
    factor: float  # waves.generation_height_scale to use
    target_height_m: float
    measured_height_m: float  # at the structure position with that factor
    converged: bool  # |measured / target - 1| <= tolerance
    iterations: list[dict]  # each run: scale, measured height (m), error, wall time (s)
    key: str
    cached: bool = False

    @property
    def error(self) -> float:
        return self.measured_height_m / self.target_height_m - 1

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        d.pop("cached")
        return d


def empty_tank_config(cfg: Config) -> Config:
    """The case's resolved tank without flaps: the tank length and dp fixed at the case's, the structure
    gauge where the first flap stands (waves.structure_distance_wavelengths). Everything that does not
    change the empty tank's wave (the flaps, the PTO, particle exclusion, the run's output and batch knobs) is set to its
    default (the speed knobs too: calibrate() runs with the case's), so every case of one wave, dp and
    tank shares the calibration. ConfigError where the record cannot hold a measurement (run.duration_s
    too short) or the flaps are placed by x."""
    from ..scene.build import resolve_wave_scene

    if cfg.case != "waves":
        raise ConfigError("case", f"wave calibration needs a 'waves' case, got {cfg.case!r}")
    if cfg.flaps.count and cfg.flaps.x_m is not None:
        raise ConfigError("flaps.x_m", "calibration measures at the structure position; give the flaps by "
                                       "waves.structure_distance_wavelengths and flaps.spacing_wavelengths instead")
    unscaled = dataclasses.replace(cfg, waves=dataclasses.replace(cfg.waves, generation_height_scale=1.0))
    resolved, scene = resolve_wave_scene(unscaled)
    empty = dataclasses.replace(
        resolved, flaps=FlapsConfig(), pto=PtoConfig(),
        checks=dataclasses.replace(resolved.checks, max_excluded_fraction=ChecksConfig().max_excluded_fraction),
        waves=dataclasses.replace(resolved.waves, sizing="fixed", height_over_dp=None, gauges_x_m=None),
        sph=dataclasses.replace(resolved.sph, dp=scene.dp_m),
        tank=dataclasses.replace(resolved.tank, length_m=scene.tank_length_m),
        run=RunConfig(duration_s=resolved.run.duration_s, output_interval_s=resolved.run.output_interval_s,
                      progress=False, checkpoint_every_s=0.0),
    ).validate()
    _, empty_scene = resolve_wave_scene(empty)
    periods = MIN_PERIODS_JONSWAP if empty.waves.kind == "jonswap" else MIN_PERIODS_REGULAR  # what the analysis needs
    need = arrival_time_s(empty_scene, empty_scene.structure_x_m) + periods * empty_scene.period_s
    if empty.run.duration_s < need:
        raise ConfigError("run.duration_s", f"{empty.run.duration_s:g} s leaves no {periods} whole periods at the "
                                            f"structure after the wave's arrival: the calibration needs at least {need:.3g} s")
    return empty


def cache_key(empty: Config) -> str:
    text = json.dumps({"format": FORMAT, "config": empty.to_dict(), "code": physics_fingerprint()}, sort_keys=True,
                      default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:KEY_HEX_DIGITS]


def upstream_key(empty: Config) -> str:
    """cache_key without the tank's length: equal for the sibling tanks whose calibrations give a first guess."""
    return cache_key(dataclasses.replace(empty, tank=dataclasses.replace(empty.tank, length_m=1.0)))


def sibling_calibration(upstream: str, cache_dir: str | Path | None, tolerance: float) -> dict | None:
    """The stored calibration (its JSON) of a sibling tank that converged to ``tolerance`` or better, or None;
    of several, the one of the first key in sort order."""
    folder = cache_folder(cache_dir)
    for path in sorted(folder.glob("*.json")) if folder.is_dir() else []:
        if path.name.endswith(".runs.json"):
            continue
        try:
            stored = json.loads(path.read_text())
        except (OSError, ValueError):
            continue
        if stored.get("converged") and stored.get("tolerance", 1) <= tolerance and _stored_upstream_key(stored) == upstream:
            return stored
    return None


def _stored_upstream_key(stored: dict) -> str | None:
    """A stored calibration's upstream key, from the empty tank it keeps, where that tank's key is still its
    own (the calibration was made by this code); else None."""
    from ..config import config_from_dict

    try:
        empty = config_from_dict(stored["empty_tank"])
    except (KeyError, TypeError, ValueError):
        return None
    return upstream_key(empty) if cache_key(empty) == stored.get("key") else None


def cache_folder(cache_dir: str | Path | None = None) -> Path:
    """CACHE/calibration: where the calibrations are kept."""
    return Path(cache_dir or output.default_cache_dir()) / "calibration"


def is_calibration_file(path: Path) -> bool:
    """Whether ``path`` is named as a calibration of the cache is (KEY.json, KEY cache_key's hex digits)."""
    return path.suffix == ".json" and re.fullmatch(f"[0-9a-f]{{{KEY_HEX_DIGITS}}}", path.stem) is not None


def result_path(key: str, cache_dir: str | Path | None = None) -> Path:
    """Where the calibration of cache key ``key`` is kept (CACHE/calibration/<key>.json)."""
    return cache_folder(cache_dir) / f"{key}.json"


def next_scale(iterations: list[dict], target_m: float) -> float:
    """The next design-height scale from the runs so far (see the module docstring), within SCALE_RANGE."""
    last = iterations[-1]
    ratio = last["scale"] * target_m / last["measured_height_m"]
    step = ratio
    if len(iterations) >= 2:
        prev = iterations[-2]
        ds, dh = last["scale"] - prev["scale"], last["measured_height_m"] - prev["measured_height_m"]
        if ds != 0 and dh / ds > 0:  # else no usable slope (noise larger than the step): the ratio
            step = last["scale"] + (target_m - last["measured_height_m"]) * ds / dh
    return min(max(step, SCALE_RANGE[0]), SCALE_RANGE[1])


def _measured_height(summary: dict, kind: str) -> float | None:
    value = summary.get("hm0_structure_m" if kind == "jonswap" else "wave_height_structure_m")
    return float(value) if value is not None else None


def calibrate(cfg: Config, device: str | None = None, cache_dir: str | Path | None = None, tolerance: float = TOLERANCE,
              max_iterations: int = 3, log=print) -> Calibration:
    """The calibration of ``cfg``'s wave in its tank (see the module docstring); from the cache when it
    holds one for the same empty tank that converged to ``tolerance`` or better (or was not converged
    with at least as many runs at that tolerance). ConfigError for a config it cannot calibrate,
    CalibrationFailed where a run diverges or measures no wave."""
    from ..errors import SimulationDiverged
    from .runner import run_case

    if not (0 < tolerance < 0.5):
        raise ValueError(f"tolerance must lie in (0, 0.5), got {tolerance!r}")
    if max_iterations < 1:
        raise ValueError(f"max_iterations must be >= 1, got {max_iterations!r}")
    empty = empty_tank_config(cfg)
    key = cache_key(empty)
    path = result_path(key, cache_dir)
    if path.is_file():
        stored = json.loads(path.read_text())
        reuse = (stored["converged"] and stored["tolerance"] <= tolerance) or (
            stored["tolerance"] == tolerance and stored["max_iterations"] >= max_iterations)
        if reuse:
            return Calibration(**{k: stored[k] for k in ("factor", "target_height_m", "measured_height_m", "converged",
                                                         "iterations", "key")}, cached=True)
    target = empty.waves.height_m
    speed = {name: getattr(cfg.run, name) for name in SPEED_KNOBS}
    runs_path = path.with_suffix(".runs.json")  # the runs of a calibration not finished yet
    iterations = json.loads(runs_path.read_text())["iterations"] if runs_path.is_file() else []
    if iterations:
        log(f"calibration: {len(iterations)} earlier run(s) from {runs_path}")
    done = any(abs(it["error"]) <= tolerance for it in iterations)
    sibling = None if iterations else sibling_calibration(upstream_key(empty), cache_dir, tolerance)
    scale = next_scale(iterations, target) if iterations else (sibling["factor"] if sibling else 1.0)
    if sibling:
        log(f"calibration: first scale {scale:.4f} from the calibration of a sibling tank ({sibling['key']}: same wave, "
            f"dp and tank up to its length)")
    for k in range(len(iterations), 0 if done else max_iterations):
        run_cfg = dataclasses.replace(empty, waves=dataclasses.replace(empty.waves, generation_height_scale=scale),
                                      run=dataclasses.replace(empty.run, progress=False, **speed))
        with tempfile.TemporaryDirectory(prefix="owsc-calibration-") as tmp:
            try:
                summary = run_case(run_cfg, Path(tmp) / "run", device=device)
            except SimulationDiverged as exc:
                raise CalibrationFailed(f"calibration run {k + 1} (scale {scale:.4g}) diverged: {exc}", diverged=True) from None
        measured = _measured_height(summary, empty.waves.kind)
        if measured is None or not measured > 0:
            raise CalibrationFailed(f"calibration run {k + 1}: no wave measured at the structure "
                                    f"({summary.get('analysis_note') or measured})")
        error = measured / target - 1
        iterations.append({"scale": scale, "measured_height_m": measured, "error": error,
                           "wall_time_s": summary["wall_time_s"], "device": summary.get("device")})
        if k == 0 and sibling:
            iterations[-1]["scale_from"] = sibling["key"]
        output.write_json(runs_path, {"iterations": iterations})
        log(f"calibration {k + 1}: scale {scale:.4f} -> H {measured:.5g} m ({100 * error:+.2f} % of {target:g} m)")
        if abs(error) <= tolerance:
            break
        scale = next_scale(iterations, target)
    best = min(iterations, key=lambda it: abs(it["error"]))
    result = Calibration(factor=best["scale"], target_height_m=target, measured_height_m=best["measured_height_m"],
                         converged=abs(best["error"]) <= tolerance, iterations=iterations, key=key)
    output.write_json(path, {**result.to_dict(), "tolerance": tolerance, "max_iterations": max_iterations,
                             "format": FORMAT, "device": iterations[-1].get("device"), "empty_tank": empty.to_dict()})
    runs_path.unlink(missing_ok=True)
    return result
