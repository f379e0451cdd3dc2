# Thesis 5.4: a swarm of 100 agents follows a path around a building; 10 random initial states.
name: building_n100
mode: indoor
duration: 600
agents:
  count: 100             # the leader is agent N = 100 (5.2)
map:
  builtin: building
random_init:
  seed: 1
  trials: 10
