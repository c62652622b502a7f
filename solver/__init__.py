"""2D weakly-compressible SPH wave tank in NVIDIA Warp (one kernel source for CPU and CUDA)."""

from .config import Config, load_config
from .errors import ConfigError, SimulationDiverged

__all__ = ["Config", "load_config", "ConfigError", "SimulationDiverged", "build_scene", "Simulator"]


def __getattr__(name):
    # Importing the simulator pulls in Warp; keep `import solver` light for config tooling.
    if name == "Simulator":
        from .core.simulator import Simulator

        return Simulator
    if name == "build_scene":
        from .scene.build import build_scene

        return build_scene
    raise AttributeError(name)
