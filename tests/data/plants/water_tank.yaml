# Water tank level: A h' = q_in - a sqrt(2 g h), the level never below empty.
plant:
  type: ode
  states: [h]
  inputs: [q_in]
  parameters:
    A: 1.0          # tank cross-section, m^2
    a: {value: 0.01, relative_sigma: 0.05}   # outlet cross-section, m^2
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
  initial_state: {h: 0.1}
  actuators:
    q_in: {min: 0, max: 0.05}
  sensors:
    level_m: {noise_sigma: 0.001}
