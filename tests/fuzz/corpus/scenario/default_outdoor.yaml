# Thesis outdoor test (4.5.2): 8 quadrotors along East, 1.5 m apart, at 4 m altitude; form the
# hexagonal formation, visit the 5 waypoints of Table 4.2, come home. Every parameter not written
# here takes its Table 4.3 value; `swarmnav run` with no file runs exactly this scenario.
# Reference of every key: docs/SCENARIO.md
name: default_outdoor
mode: outdoor
clock: lockstep
seed: 1
duration: 300          # s; the thesis run took about 120 s (4.5.3)
agents:
  count: 8             # 4.5.2 text says N = 8 (Table 4.3 says 7: see outdoor_7.yaml)
  first_id: 1
  spacing: 1.5         # m along East = d_i (Table 4.3)
  origin: [0, 0, -4]   # leader (first in line) at the local origin, 4 m up (NED down = -4)
leader: 1
waypoints:             # Table 4.2, local NED coordinates of the leader's initial frame, m
  - [0.0, 0.0, -4.0]
  - [11.0, 0.0, -4.0]
  - [11.0, -15.5, -4.0]
  - [0.0, -15.5, -4.0]
  - [0.0, 0.0, -4.0]
outdoor:               # Table 4.3
  Ts: 0.1
  d_q: 0.55
  d_i: 1.5
  d_c: 1.65
  d_r: 5.0
  alpha_deg: 0.0
  u_sat: 2.0
  v_sat: 0.5
  eps_r: 0.5
  delta_w_th: 2.0
  T_msg: 2.0
  T_ini: 5.0
  T_fol: 10.0
  T_led: 10.0
  T_del: 5.0
  T_for: 40.0
  T_end: 10.0
channel:
  tau_com: 0.2         # s, measured one-hop delay (4.5.3)
  d_com: 100.0         # m, > (N-1)*d_r = 35 m: the whole swarm is one hop
  loss: 0.0
