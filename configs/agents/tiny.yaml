# Agent hyperparameters for the tiny CPU scene (configs/tiny/single_flap.yaml): seconds-long smoke runs.
owsc_env/OWSC-v0:
  env:
    control_interval_s: 0.01
    episode_s: 0.05
    nu_min: 0.1
    nu_max: 10.0
    damping_map: log
    warm_phases: 2
    warmup_s: 0.2
  n_envs: 2
  n_timesteps: 32
  checkpoint_steps: 16
  ppo:
    policy: MlpPolicy
    normalize: true
    n_steps: 8
    batch_size: 16
    n_epochs: 1
    policy_kwargs: {net_arch: [16], activation_fn: tanh}
  sac:
    policy: MlpPolicy
    normalize: false
    learning_starts: 8
    batch_size: 16
    train_freq: 1
    gradient_steps: 2
    policy_kwargs: {net_arch: [16]}
