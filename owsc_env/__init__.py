"""Gymnasium environments for PTO control of OWSC flaps in the SPH wave tank.

``import owsc_env`` registers ``owsc_env/OWSC-v0`` by a string entry point and imports no Warp;
the env classes load the solver when first used::

    import gymnasium as gym, owsc_env
    env = gym.make("owsc_env/OWSC-v0", config="configs/tiny/single_flap.yaml", device="cpu")
    envs = gym.make_vec("owsc_env/OWSC-v0", num_envs=4, config="configs/tiny/single_flap.yaml", device="cpu")

- :class:`owsc_env.env.OWSCEnv`: one tank (its docstring is the spec);
- :class:`owsc_env.vector_env.OWSCVectorEnv`: ``num_envs`` independent tanks in one Simulator;
- :class:`owsc_env.wrappers.PhysicalDamping`: actions in N m s/rad per m.
"""

from gymnasium.envs.registration import register

register(id="owsc_env/OWSC-v0", entry_point="owsc_env.env:OWSCEnv",
         vector_entry_point="owsc_env.vector_env:OWSCVectorEnv")

_LAZY = {"OWSCEnv": "owsc_env.env", "OWSCVectorEnv": "owsc_env.vector_env", "PhysicalDamping": "owsc_env.wrappers",
         "DampingMap": "owsc_env.action"}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(name)


__all__ = list(_LAZY)
