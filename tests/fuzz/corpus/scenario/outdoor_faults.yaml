# Past the thesis (6.2): the default outdoor mission over a lossy channel, a follower killed
# during the flight and the leader killed later (the thesis aborts on leader loss).
name: outdoor_faults
mode: outdoor
clock: lockstep
seed: 42
channel:
  tau_com: 0.2
  loss: 0.05
  burst_length: 3
faults:
  - {t: 60, agent: 5, kind: kill}
  - {t: 90, agent: 1, kind: kill}
on_failure: hover
