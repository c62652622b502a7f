# Agent hyperparameters for owsc train (agents/agent_config.py explains the layout), paper scale
# (d = 0.36-0.45 m, nu_opt of linear theory 7.5 (WC1) and 24.7 (WC4) N m s/rad per m).
# Timesteps count tank-control steps: 80000 = 1250 steps of a 64-tank batch (configs/agents/README.md).
owsc_env/OWSC-v0:
  env:
    control_interval_s: 0.15   # 12 actions per WC4 period (1.8 s), 8.4 per WC1 period (1.26 s)
    episode_s: 3.6             # 2 WC4 periods; beyond the clean window (1.5-1.8 s): re-reflections included
    nu_min: 1.0
    nu_max: 200.0
    damping_map: log
    warm_phases: 8
  n_envs: 64
  n_timesteps: 80000
  checkpoint_steps: 10240
  ppo:
    policy: MlpPolicy
    normalize: false           # the observation is already of order one and the reward a capture factor
    n_steps: 32                # per tank: 2048 transitions per update with 64 tanks
    batch_size: 256
    n_epochs: 10
    gamma: 0.9                 # the power of an interval depends on the last period or so, not on the far future
    gae_lambda: 0.9
    learning_rate: 0.0003
    clip_range: 0.2
    ent_coef: 0.0
    policy_kwargs: {net_arch: [64, 64], activation_fn: tanh, log_std_init: -1.0}
  sac:
    policy: MlpPolicy
    normalize: false
    buffer_size: 100000
    learning_starts: 2048      # 32 steps of the batch with random actions
    batch_size: 256
    train_freq: 1              # one env.step of the batch = 64 transitions ...
    gradient_steps: 16         # ... then 16 gradient steps: 0.25 updates per transition
    gamma: 0.9
    tau: 0.01
    learning_rate: 0.0003
    ent_coef: auto
    policy_kwargs: {net_arch: [64, 64], activation_fn: relu}
