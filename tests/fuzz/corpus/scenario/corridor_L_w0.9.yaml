# Thesis 5.4, Fig. 5.13: L-shaped corridor, length 10 m, width 0.9 m, N = 30 random initial
# states, 30 trials. Table 5.1 defaults.
name: corridor_L_w0.9
mode: indoor
duration: 120
map:
  builtin: corridor_L
  width: 0.9
  length: 10.0
random_init:
  count: 30
  seed: 1
  trials: 30
