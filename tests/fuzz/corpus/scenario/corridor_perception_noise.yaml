name: corridor_noise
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
noise:
  relative: {sigma: 0.02}
  obstacle: {sigma: [0.02, 0.02]}
  miss: 0.05
