"""The files of an ``owsc train`` run folder and how to read them back (no SB3 needed to read the config)."""

from __future__ import annotations

from pathlib import Path

import yaml

CONFIG = "config.yaml"  # resolved env config, env arguments, algorithm, hyperparameters, command
MODEL = "model.zip"  # the model at the end of the last training command
VECNORMALIZE = "vecnormalize.pkl"  # VecNormalize statistics, where the agent config normalises
CHECKPOINTS = "checkpoints"  # model_<steps>_steps.zip (+ replay buffer, VecNormalize) every checkpoint_steps


def run_dir(path) -> Path:
    """The run folder of ``path`` (the folder itself, or the folder of a model .zip in it or in checkpoints/)."""
    p = Path(path)
    if p.is_dir():
        return p
    return p.parent.parent if p.parent.name == CHECKPOINTS else p.parent


def read_config(path) -> dict:
    """The run's config.yaml; FileNotFoundError naming it where ``path`` is no run folder."""
    f = run_dir(path) / CONFIG
    if not f.is_file():
        raise FileNotFoundError(f"{path} is not an owsc train run folder (no {f})")
    with open(f) as fh:
        return yaml.safe_load(fh)


def model_file(path) -> Path:
    """The model .zip that ``path`` names: itself if a .zip, else the run folder's model.zip."""
    p = Path(path)
    return p if p.suffix == ".zip" else run_dir(p) / MODEL
