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
