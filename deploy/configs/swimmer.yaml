# CLRVis on swimmer. Every field and its default is documented where its struct is declared
# (core/config.h, learner/ppo_config.h).
env:
  name: swimmer
  seed: 0
render:
  width: 100
  height: 100
dds:
  domain_id: 0
  profile: clrvis_participant
# stable-baselines3 PPO defaults, as the paper used for swimmer
ppo:
  n_envs: 1
  n_steps: 2048
  batch_size: 64
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 0.0003
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  normalize_obs: true       # not in SB3's defaults; CleanRL's wrappers (see docs/algorithms.md)
  normalize_reward: true
  hidden: [64, 64]
  activation: tanh
# the paper's Algorithm 1 (appendix: feedback every 250k steps for Reacher and Swimmer, 100k
# for HalfCheetah; 2000 states shown each time); learner/learner_config.h documents the rest
learner:
  feedback_interval: 250000
  rounds: 8
  states_per_round: 2000
actors:
  count: 2
  envs: 1
# the simulated human ranks 6 of the map's 30 Ward clusters (the paper does not say how many):
# M chosen on held-out seeds 100-102 by the rule docs/experiment.md fixed before the sweep ran
# (results/reacher-break-even-heldout/, results/half_cheetah-break-even-heldout/: M = 6 was
# ahead of DRLHP at its modelled cost in 85% and 100% of the bootstrap resamples, the most of
# M = 4, 6, 8, 12, 16). It is charged what the human-time model gives a 6-ranking on this env's
# maps (results/human_time/swimmer/: 164.7 ± 0.2 s over rounds 0, 3 and 7; `deploy/human_time.sh`,
# docs/algorithms.md, "The human-time model").
# At equal human time DRLHP gets floor(164.7 / 3) = 54 comparisons a round.
labeler:
  simulated_human:
    ranked_clusters: 6
    seconds_per_ranking: 164.7
