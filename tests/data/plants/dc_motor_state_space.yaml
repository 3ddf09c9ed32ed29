# DC motor speed, armature voltage in (V), shaft speed out (rad/s):
#   J omega' = -b omega + K i,   L i' = -K omega - R i + V
plant:
  type: state_space
  parameters:
    J: {value: 0.01, relative_sigma: 0.1}   # rotor inertia, kg m^2
    b: {value: 0.1, relative_sigma: 0.1}    # viscous friction, N m s
    K: 0.01                                  # torque and back-emf constant, N m/A
    R: 1.0                                   # armature resistance, ohm
    L: 0.5                                   # armature inductance, H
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
