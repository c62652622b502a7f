"""Runs a configured case to its end: samples, time series, summary.json, divergence handling."""

from __future__ import annotations

import json
import signal
import threading
import time
from pathlib import Path

import numpy as np
import yaml

from ..cases import CASES
from ..config import Config
from ..core.constants import CFL_CHECKED_MAX, CFL_CHECKED_MAX_FLAPS, CFL_CHECKED_MAX_FLAPS_EXTRAPOLATED
from ..errors import RunStopped, SimulationDiverged
from . import output


def sample_times(cfg: Config, extra: list[float]) -> list[float]:
    dur, dt_out = cfg.run.duration_s, cfg.run.output_interval_s
    n = int(np.floor(dur / dt_out + 1e-9))
    times = {round(k * dt_out, 12) for k in range(1, n + 1)} | {dur} | {t for t in extra if 0 < t < dur}
    return sorted(times)


CHECKPOINT = "checkpoint.npz"


def scheme_warnings(cfg: Config) -> list[str]:
    """Warnings about the scheme's settings themselves (not the scene): a CFL beyond the checked range,
    a combination known to diverge."""
    out = []
    if cfg.sph.integrator == "verlet" and cfg.sph.alpha_visc == 0 and cfg.sph.coef_h > 1.5:
        out.append(f"sph.integrator = verlet with sph.alpha_visc = 0 and sph.coef_h = {cfg.sph.coef_h:g} diverged "
                   "within two seconds on the WC4 flap at H/dp 15 (0.5-0.8 s with DBC and extrapolated walls before "
                   "Verlet's leapfrog spanned the steps it took, 1.33 s with DBC after; benchmarks/RESULTS.md)")
    if cfg.sph.integrator == "verlet" and cfg.flaps.count:
        out.append("sph.integrator = verlet with flaps: on the tiny flap scene (configs/tiny) the flap's torque is "
                   "noisy and its mean PTO power 4-36 times the symplectic integrator's; at H/dp 15 with alpha 0.003 "
                   "and coef_h 1.3 its power was within 0.5 % (benchmarks/RESULTS.md)")
    if cfg.flaps.count and cfg.sph.boundary_density == "extrapolated" and cfg.sph.cfl > CFL_CHECKED_MAX_FLAPS_EXTRAPOLATED:
        out.append(f"sph.cfl = {cfg.sph.cfl:g} is above {CFL_CHECKED_MAX_FLAPS_EXTRAPOLATED:g}, the largest a flap's "
                   "answers were checked at with sph.boundary_density = extrapolated: the WC4 flap diverges at 0.4 "
                   "(benchmarks/RESULTS.md)")
    elif cfg.flaps.count and cfg.sph.cfl > CFL_CHECKED_MAX_FLAPS:
        out.append(f"sph.cfl = {cfg.sph.cfl:g} is above {CFL_CHECKED_MAX_FLAPS:g}, the largest a flap's answers were "
                   "checked at: the WC4 flap diverges at 0.6 (benchmarks/RESULTS.md)")
    elif cfg.sph.cfl > CFL_CHECKED_MAX:
        out.append(f"sph.cfl = {cfg.sph.cfl:g} is above {CFL_CHECKED_MAX:g}, the largest the answers were checked at: "
                   "the standing wave's loss doubles at 0.8 and it diverges at 1.0 (benchmarks/RESULTS.md)")
    return out


def check_scene(cfg: Config) -> list[str]:
    """Resolves and checks the scene the Simulator will build from ``cfg`` without building it, so a
    layout that cannot be built raises its ConfigError before a run folder exists. Returns the
    warnings the run will carry (``warnings`` in its summary)."""
    if cfg.case == "waves":
        from ..scene.build import resolve_wave_scene

        return run_warnings(cfg, resolve_wave_scene(cfg)[1])
    if cfg.flaps.count:
        from ..scene.tank import flap_hinges_m

        flap_hinges_m(cfg)
    return run_warnings(cfg, None)


def run_warnings(cfg: Config, wave) -> list[str]:
    """Everything a run warns of (``warnings`` in its summary): the scheme's settings, then the wave
    scene's ``validity_warnings`` (``wave``: the resolved WaveScene, or None)."""
    return scheme_warnings(cfg) + (list(wave.validity_warnings) if wave is not None else [])


def _write_checkpoint(out_dir: Path, sim, case, rows, next_index: int) -> None:
    meta = {"rows": rows, "case": case.state_dict(), "next_sample": next_index, "wall_time_s": sim.wall_time_s}
    arrays = {f"sim.{k}": v for k, v in sim.save_state().items()}
    arrays["meta_json"] = np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)
    output.write_npz(out_dir / CHECKPOINT, **arrays)


class StopSignals:
    """While a run is going, SIGTERM and SIGINT only ask it to stop: the runner finishes the sample it is
    on, writes a checkpoint and raises RunStopped, so a run killed by a time limit (``timeout``, a
    batch scheduler) loses nothing. A second signal stops at once (KeyboardInterrupt).

    Nested (a run inside a sweep that also stops on signals): the inner one starts with the signal the
    outer one has received, and hands a signal it received back to the outer one on exit."""

    SIGNALS = (signal.SIGTERM, signal.SIGINT)

    def __init__(self):
        self.received: str | None = None
        self._previous = {}

    def _outer(self):
        """The StopSignals whose handler this one replaced, if any."""
        handler = self._previous.get(signal.SIGTERM)
        owner = getattr(handler, "__self__", None)
        return owner if isinstance(owner, StopSignals) else None

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():  # handlers can only be set there
            self._previous = {s: signal.signal(s, self._handle) for s in self.SIGNALS}
        outer = self._outer()
        if outer is not None:
            self.received = outer.received
        return self

    def _handle(self, signum, frame):
        if self.received is not None:
            raise KeyboardInterrupt
        self.received = signal.Signals(signum).name

    def __exit__(self, *exc):
        for s, handler in self._previous.items():
            signal.signal(s, handler)
        outer = self._outer()
        if outer is not None and outer.received is None:
            outer.received = self.received
        return False


def read_checkpoint(out_dir: Path):
    """(State snapshot keyed as Simulator.save_state, run metadata) of a run folder's checkpoint."""
    with np.load(out_dir / CHECKPOINT) as f:
        meta = json.loads(bytes(f["meta_json"]).decode())
        snap = {k[4:]: f[k] for k in f.files if k.startswith("sim.")}
    return snap, meta


def run_case(cfg: Config, out_dir: Path, device: str | None = None, progress: bool | None = None,
             resume: bool = False) -> dict:
    """Runs ``cfg`` and writes into ``out_dir``: config.yaml, timeseries.csv, particles_final.npz, summary.json.

    Every ``run.checkpoint_every_s`` of wall time the whole state goes to ``checkpoint.npz``;
    ``resume=True`` continues from it (same samples, same results as an uninterrupted run).
    Returns the summary. A diverged run still writes its summary (``diverged: true`` and the
    reason) and then raises :class:`SimulationDiverged`.
    """
    from ..core.simulator import Simulator
    from ..scene.build import build_scene

    out_dir = Path(out_dir)
    t_setup = time.perf_counter()
    scene = build_scene(cfg)
    sim = Simulator(scene, device)
    setup_s = time.perf_counter() - t_setup
    cfg = scene.config  # as resolved by the scene builder (waves: tank length, dp, paddle motion)
    case = CASES[cfg.case](scene)
    times = sample_times(cfg, case.extra_sample_times())
    if resume:
        if not (out_dir / CHECKPOINT).is_file():
            raise FileNotFoundError(f"{out_dir} holds no {CHECKPOINT} to resume from")
        snap, meta = read_checkpoint(out_dir)
        sim.load_state(snap)
        sim.wall_time_s = meta["wall_time_s"]
        case.load_state_dict(meta["case"])
        rows, start = meta["rows"], meta["next_sample"]
    else:
        output.write_text(out_dir / "config.yaml", yaml.safe_dump(cfg.to_dict(), sort_keys=False))
        rows, start = [case.sample(0.0, sim)], 0
    diverged: SimulationDiverged | None = None
    show = cfg.run.progress if progress is None else progress
    bar = None
    if show:
        from tqdm import tqdm

        bar = tqdm(total=cfg.run.duration_s, unit="s sim", desc=cfg.case, bar_format="{l_bar}{bar}| {n:.3f}/{total:.3f} s [{elapsed}<{remaining}]")

    def on_block(t):
        if bar is not None:
            bar.n = min(t, cfg.run.duration_s)
            bar.refresh()

    last_checkpoint = time.perf_counter()
    vtk_every = cfg.run.vtk_interval_s

    def maybe_vtk(t):
        # A snapshot at each sample time that reaches the next multiple of the VTK interval.
        if vtk_every > 0:
            k = int(np.floor(t / vtk_every + 1e-9))
            if k * vtk_every > t - cfg.run.output_interval_s + 1e-9 or t == 0.0:
                from .vtk import write_particles_vtk

                write_particles_vtk(out_dir / "vtk" / f"particles_{k:05d}.vtk", sim.particles(), t)

    if not resume:
        maybe_vtk(0.0)
    chosen = sorted(t for t in (cfg.run.vtk_times_s or []) if 0 < t <= cfg.run.duration_s)
    with StopSignals() as stop:
        try:
            for index in range(start, len(times)):
                t_prev = times[index - 1] if index > 0 else 0.0
                for t_vtk in (t for t in chosen if t_prev < t <= times[index]):
                    from .vtk import write_particles_vtk

                    sim.advance_to(t_vtk, on_block=on_block)  # lands exactly on t_vtk; no time-series row
                    write_particles_vtk(out_dir / "vtk" / f"particles_t{t_vtk:.4f}.vtk", sim.particles(), t_vtk)
                sim.advance_to(times[index], on_block=on_block)
                rows.append(case.sample(times[index], sim))
                output.write_csv(out_dir / "timeseries.csv", rows)
                maybe_vtk(times[index])
                stopping = stop.received is not None and index + 1 < len(times)
                due = cfg.run.checkpoint_every_s > 0 and time.perf_counter() - last_checkpoint >= cfg.run.checkpoint_every_s
                if stopping or due:
                    _write_checkpoint(out_dir, sim, case, rows, index + 1)
                    last_checkpoint = time.perf_counter()
                if stopping:
                    raise RunStopped(out_dir, times[index], stop.received)
        except SimulationDiverged as exc:
            diverged = exc
        finally:
            if bar is not None:
                bar.close()

    m = sim.model
    steps = sim.steps
    summary = {
        "case": cfg.case,
        "particles": m.n, "fluid_particles": m.n_fluid, "boundary_particles": m.n - m.n_fluid, "tanks": m.n_tanks,
        "steps": steps, "sim_time_s": sim.time_s, "wall_time_s": sim.wall_time_s,
        "compile_time_s": sim.compile_time_s, "setup_time_s": setup_s,
        "particle_steps_per_s": (m.n * steps / sim.wall_time_s) if sim.wall_time_s > 0 else None,
        "device": sim.device_name, "excluded_particles": sim.excluded_particles().tolist(),
        "diverged": diverged is not None,
        "divergence": diverged.to_dict() if diverged else None,
        "dp_m": m.dp, "h_m": m.h, "c0_m_s": m.c0, "integrator": cfg.sph.integrator,
        "density_diffusion": cfg.sph.density_diffusion, "resumed": resume,
        "warnings": run_warnings(cfg, scene.wave),
    }
    if diverged is None:
        summary.update(case.summary())
        parts = sim.particles()
        output.write_npz(out_dir / "particles_final.npz", **parts)
    output.write_json(out_dir / "summary.json", summary)
    (out_dir / CHECKPOINT).unlink(missing_ok=True)
    if diverged is not None:
        raise diverged
    return summary
