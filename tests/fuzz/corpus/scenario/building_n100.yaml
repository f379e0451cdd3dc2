# Thesis 5.4: a swarm of 100 agents follows a path around a building; 10 random initial states.
name: building_n100
mode: indoor
duration: 600
agents:
  count: 100             # the leader is agent N = 100 (5.2)
map:
  builtin: building
transport:
  topology: relay        # 100 processes: through the sim (p2p discovery of 100 does not finish here, docs/PERFORMANCE.md)
random_init:
  seed: 1
  trials: 10
