# The closed loop of specs/examples/dc_motor_speed.yaml: the DC motor of docs/plants.md (J = 0.01,
# b = 0.1, K = 0.01, R = 1, L = 0.5; 0.0999 rad/s per volt), a +-12 V drive slewing at 1000 V/s,
# a speed sensor with 1 mrad/s of noise and quantum. The set-point steps to 0.5 rad/s at 0.1 s;
# from 2 s a load takes 1 V of the drive. 10 variants draw J and b with their 10 % sigma. The
# fuzzy gains are a hand-picked start (overshoot about the PI's 10 %); `flcgen tune` improves both.
name: dc_motor_speed
duration_s: 4
variants: 10
plant:
  type: state_space
  parameters:
    J: {value: 0.01, relative_sigma: 0.1}
    b: {value: 0.1, relative_sigma: 0.1}
    K: 0.01
    R: 1.0
    L: 0.5
  states: [omega, current]
  inputs: [voltage]
  outputs: [speed]
  A: [[-b/J, K/J], [-K/L, -R/L]]
  B: [[0], [1/L]]
  C: [[1, 0]]
  actuators:
    voltage: {min: -12, max: 12, rate_per_s: 1000}
  sensors:
    speed: {noise_sigma: 0.001, quantum: 0.001}
reference: {type: step, at_s: 0.1, to: 0.5}
disturbances:
  - {input: voltage, signal: {type: step, at_s: 2, to: -1}}
controller:
  inputs:
    error: {source: error, gain: 0.5}                           # 2 rad/s of error is the term PB
    change_of_error: {source: change_of_error, gain: 10, filter_s: 0.02}
  outputs:
    du: {drives: voltage, mode: incremental, gain: 5}           # 5 V per unit of du and period
pid: {kp: 40, ki: 200, anti_windup: clamping}
objective: {iae: 1, overshoot_pct: 0.01}
