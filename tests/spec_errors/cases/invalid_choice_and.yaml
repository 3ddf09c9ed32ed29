# expect: inference.and: expected one of min, product, bounded_difference, drastic_product, einstein_product, hamacher_product, nilpotent_minimum, got 'maximum'
# at: 35:8
flcgen: 1
name: nguyen_vu_2021
prefix: nv
description: Fuzzy heading controller of Nguyen & Vu (2021), Tables 1 and 2

inputs:
  - name: heading_error
    unit: rad
    role: heading_error
    range: [-3.141592653589793, 3.141592653589793]
    terms:
      partition:
        names: [VBL, BL, L, SL, Z, SR, R, BR, VBR]
        peaks: [-3.141592653589793, -1.2, -0.6, -0.25, 0.0, 0.25, 0.6, 1.2, 3.141592653589793]
  - name: velocity
    unit: m/s
    role: velocity
    range: [0.0, 1.5]
    terms:
      partition:
        names: [VS, S, M, F, VF]
        peaks: [0.0, 0.3, 0.6, 0.9, 1.2]

output:
  name: omega
  unit: rad/s
  type: constant
  range: [-5.0, 5.0]
  default: 0.0
  terms: {VBL: -5.0, BL: -3.0, L: -1.75, SL: -0.5, Z: 0.0, SR: 0.5, R: 1.75, BR: 3.0, VBR: 5.0}

inference:
  and: maximum
  defuzzification: weighted_average

rules:
  matrix:
    rows: heading_error
    columns: velocity
    column_terms: [VS, S, M, F, VF]
    table:
      VBL: [BR, VBR, VBR, VBR, VBL]
      BL:  [BR, BR,  VBR, VBR, VBR]
      L:   [R,  R,   BR,  BR,  BR]
      SL:  [SR, SR,  R,   R,   R]
      Z:   [Z,  Z,   Z,   Z,   Z]
      SR:  [SL, SL,  L,   L,   L]
      R:   [L,  L,   BL,  BL,  BL]
      BR:  [BL, BL,  VBL, VBL, VBL]
      VBR: [BL, VBL, VBL, VBL, VBL]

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
