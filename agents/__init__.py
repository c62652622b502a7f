"""Controllers that drive the OWSC envs (owsc_env) and the tools around them.

- ``agents.policies.ConstantDamping``: the paper's fixed linear PTO as a policy;
- ``agents.evaluate``: ``owsc evaluate`` (a policy through ``env.step``; time series, summary, figure);
- ``agents.sb3_vec_env.OWSCSB3VecEnv``: OWSCVectorEnv as a stable-baselines3 VecEnv (needs the ``[rl]`` extra).
"""
