# The closed loop of specs/examples/water_tank_level.yaml: the water tank of docs/plants.md,
# A dh/dt = q_in - a sqrt(2 g h) (A = 1 m^2, a = 0.01 m^2), an inflow valve of 0 to 0.05 m^3/s
# with a 0.01 m^3/s/s slew limit, a 1 mm level sensor with 0.5 mm of noise. The level starts at
# 0.2 m (inflow 0.0198 m^3/s holds it) and the set-point steps to 0.8 m at 20 s; from 250 s a
# leak takes 0.005 m^3/s of the inflow. The linearised time constant 2 A sqrt(h) / (a sqrt(2 g))
# is 20 s at 0.2 m and 40 s at 0.8 m.
# The PID baseline is a PI tuned by hand for the middle of that range.
name: water_tank_level
duration_s: 400
variants: 10   # robustness trials: the outlet a drawn with its 5 % sigma, the sensor noise re-drawn
plant:
  type: ode
  states: [h]
  inputs: [q_in]
  parameters:
    A: 1.0
    a: {value: 0.01, relative_sigma: 0.05}
    g: 9.81
  definitions:
    outflow: a * sqrt(2 * g * max(h, 0))
  derivatives:
    h: (q_in - outflow) / A
  outputs:
    level_m: h
  clamp:
    h: [0, null]
  substeps: 2
  initial_state: {h: 0.2}
  initial_input: [0.0198]
  actuators:
    q_in: {min: 0, max: 0.05, rate_per_s: 0.01}
  sensors:
    level_m: {noise_sigma: 0.0005, quantum: 0.001}
reference: {type: step, at_s: 20, from: 0.2, to: 0.8}
disturbances:
  - {input: q_in, signal: {type: step, at_s: 250, to: -0.005}}
controller:
  inputs:
    error: {source: error, gain: 2}
    change_of_error: {source: change_of_error, gain: 40, filter_s: 1}
  outputs:
    du: {drives: q_in, mode: incremental, gain: 0.002}
pid: {kp: 0.1, ki: 0.004, anti_windup: clamping}
objective: {iae: 1, overshoot_pct: 0.1}
