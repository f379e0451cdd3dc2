# outdoor_quadrotor.yaml with noisy own-state estimates: sigma = 0.1 m on position and 0.1 m/s on
# velocity per axis (thesis Fig. 3.16), and the limiter's hold threshold eps_lim = 3 sigma (3.2.6).
# Without the threshold: outdoor.control.eps_lim: 0. docs/FIDELITY.md "Vehicle: rigid-body quadrotor".
name: outdoor_quadrotor_noise
mode: outdoor
vehicle: quadrotor
noise:
  position:
    sigma: 0.1
  velocity:
    sigma: 0.1
outdoor:
  control:
    eps_lim: 0.3
