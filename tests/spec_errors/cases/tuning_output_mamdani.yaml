# expect: tuning.output: output 'omega' is of type mamdani; tune moves the constants of a single constant output only (remove tuning.output)
# at: 77:11
flcgen: 1
name: mamdani_heading
prefix: mh
description: Mamdani heading controller, min implication, max aggregation, centroid

inputs:
  - name: heading_error
    unit: rad
    role: heading_error
    range: [-3.141592653589793, 3.141592653589793]
    terms:
      partition:
        names: [NB, NS, ZE, PS, PB]
        peaks: [-1.5, -0.5, 0.0, 0.5, 1.5]
  - name: velocity
    unit: m/s
    role: velocity
    range: [0.0, 1.5]
    terms:
      - {name: SLOW, shape: left_shoulder, points: [0.2, 0.6]}
      - {name: MED, shape: trapezoid, points: [0.2, 0.6, 0.8, 1.2]}
      - {name: FAST, shape: right_shoulder, points: [0.8, 1.2]}

output:
  name: omega
  unit: rad/s
  type: mamdani
  range: [-5.0, 5.0]
  default: 0.0
  terms:
    - {name: NB, shape: left_shoulder, points: [-5.0, -3.0]}
    - {name: NS, shape: triangle, points: [-3.5, -1.5, 0.0]}
    - {name: ZE, shape: trapezoid, points: [-1.0, -0.25, 0.25, 1.0]}
    - {name: PS, shape: triangle, points: [0.0, 1.5, 3.5]}
    - {name: PB, shape: right_shoulder, points: [3.0, 5.0]}

inference:
  and: product
  implication: min
  aggregation: max
  defuzzification: centroid
  resolution: 100
  sampling: midpoint

rules:
  matrix:
    rows: heading_error
    columns: velocity
    column_terms: [SLOW, MED, FAST]
    table:
      NB: [PS, PB, PB]
      NS: [PS, PS, PS]
      ZE: [ZE, ZE, ZE]
      PS: [NS, NS, NS]
      PB: [NS, NB, NB]

conventions:
  heading_error: robot_minus_target
  omega: counterclockwise_positive

robot:
  wheel_radius_m: 0.075
  track_width_m: 0.40
  wheel_speed_limit_radps: 30.0

control_period_s: 0.01

guidance:
  lookahead_time_s: 0.5
  lookahead_distance_m: 0.0

tuning:
  breakpoints:
    heading_error: {symmetric: true}
  output: {symmetric: true}
