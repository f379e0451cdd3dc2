# Thesis 5.4, Fig. 5.13: straight corridor, length 10 m, width 0.9 m, N = 30 random eligible
# initial states (30 trials in a study, trial k seeded random_init.seed + k). Table 5.1 defaults.
name: corridor_straight_w0.9
mode: indoor
duration: 120            # s; a swarm not through by then is stuck
map:
  builtin: corridor_straight
  width: 0.9
  length: 10.0
random_init:
  enabled: true
  count: 30
  seed: 1
  trials: 30
