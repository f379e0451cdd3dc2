# The thesis outdoor test (4.5.2, as default_outdoor.yaml) flown by the rigid-body quadrotor of
# thesis 3.1 behind its inner attitude loop, every agent told its true state.
# docs/FIDELITY.md "Vehicle: rigid-body quadrotor".
name: outdoor_quadrotor
mode: outdoor
vehicle: quadrotor
