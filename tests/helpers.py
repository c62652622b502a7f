"""CPU-sized scenes shared by the tests."""

from solver.config import load_config

# Still water, 0.4 m x 0.3 m at dp = 0.02 m (15 particles deep, ~600 particles).
HYDROSTATIC = ["case=hydrostatic", "tank.length_m=0.4", "tank.height_m=0.45", "tank.water_depth_m=0.3",
               "sph.dp=0.02", "settling.duration_s=1.0", "run.duration_s=2.0", "run.output_interval_s=0.25",
               "run.progress=false"]

# Martin & Moyce dam break, a = 0.2 m, at dp = a / 40 (~4500 particles).
DAM_BREAK = ["run.progress=false"]


def hydrostatic(*extra):
    return load_config(None, HYDROSTATIC + list(extra))


def dam_break(*extra):
    return load_config("configs/validation/dam_break.yaml", DAM_BREAK + list(extra))


# The tiny single-flap scene for env tests: short control intervals, a 0.2 s warm-up, 2 warm phases.
TINY = "configs/tiny/single_flap.yaml"
ENV_FAST = dict(overrides=["run.block_steps=8"], control_interval_s=0.025, episode_s=0.075, warm_phases=2,
                warmup_s=0.2, nu_min=0.1, nu_max=10.0, device="cpu")


# Synthetic rows of owsc sweep's table (agents.sweep.schema), for the tests of what reads the table.
SWEEP_FLUX_W_M = 2.0  # incident energy flux of every synthetic row: CF = P / 2


def sweep_row(case, powers, shape="rectangular", wc="wc4", damping=10.0, spacing=None, dp=0.01, wall=10.0,
              diverged=False):
    """One row of owsc sweep's table: every column of its schema, ``powers`` per flap (W/m)."""
    from agents import sweep

    r = dict.fromkeys(sweep.schema(2).names)
    r.update(case=case, layout="single" if len(powers) == 1 else "dual", shape=shape, wave_condition=wc,
             flaps=len(powers), spacing_wavelengths=spacing, damping=damping, window_start_s=11.54,
             window_end_s=20.54, incident_energy_flux_w_m=SWEEP_FLUX_W_M, dp_m=dp, particles_per_tank=1000,
             tanks_in_batch=6, wall_time_per_tank_s=wall, device="cpu (CPU)", diverged=diverged,
             divergence="density" if diverged else None)
    if not diverged:
        r.update(power_total_w=sum(powers), capture_factor_total=sum(powers) / SWEEP_FLUX_W_M)
        for f, p in enumerate(powers):
            r.update({f"power_{f}_w": p, f"capture_factor_{f}": p / SWEEP_FLUX_W_M, f"angle_amplitude_{f}_rad": 0.1})
    return r


def write_sweep_table(folder, rows):
    """``rows`` as owsc sweep writes them (results.parquet and .csv in ``folder``); the Parquet path."""
    from agents import sweep

    sweep.write_table(folder, rows, sweep.schema(2))
    return folder / "results.parquet"


def sigterm_when(command: str, args: list[str], ready) -> tuple[int, str]:
    """``owsc COMMAND ARGS`` in a subprocess, sent SIGTERM as soon as ``ready()`` is true (e.g. a checkpoint
    file exists); its exit code and stderr."""
    import signal
    import subprocess
    import sys
    import time

    proc = subprocess.Popen([sys.executable, "-m", "agents.cli", command, *args], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 300
        while not ready() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=300)
    finally:
        proc.kill()
    return proc.returncode, err
