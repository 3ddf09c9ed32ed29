# expect: input 'heading_error'.terms[2]: unknown key 'sigam' (did you mean 'sigma'?); expected one of name, label, shape, height, mean, sigma
# at: 16:48
flcgen: 1
name: gaussian_heading
prefix: gh
description: Sugeno heading controller with Gaussian, two-sided Gaussian and bell terms

inputs:
  - name: heading_error
    unit: rad
    role: heading_error
    range: [-3.141592653589793, 3.141592653589793]
    terms:
      - {name: NB, shape: gaussian2, left_mean: -3.141592653589793, left_sigma: 0.5, right_mean: -1.2, right_sigma: 0.4}
      - {name: NS, shape: gaussian, mean: -0.6, sigma: 0.25}
      - {name: ZE, shape: gaussian, mean: 0.0, sigam: 0.2}
      - {name: PS, shape: gaussian, mean: 0.6, sigma: 0.25}
      - {name: PB, shape: gaussian2, left_mean: 1.2, left_sigma: 0.4, right_mean: 3.141592653589793, right_sigma: 0.5}
  - name: velocity
    unit: m/s
    role: velocity
    range: [0.0, 1.5]
    terms:
      - {name: SLOW, shape: bell, center: 0.0, width: 0.4, slope: 2.0}
      - {name: MED, shape: bell, center: 0.75, width: 0.3, slope: 2.5}
      - {name: FAST, shape: bell, center: 1.5, width: 0.4, slope: 2.0}

output:
  name: omega
  unit: rad/s
  type: constant
  range: [-5.0, 5.0]
  default: 0.0
  terms: {NB: -5.0, NM: -3.0, NS: -1.0, ZE: 0.0, PS: 1.0, PM: 3.0, PB: 5.0}

inference:
  and: product
  defuzzification: weighted_average

rules:
  matrix:
    rows: heading_error
    columns: velocity
    column_terms: [SLOW, MED, FAST]
    table:
      NB: [PM, PB, PB]
      NS: [PS, PS, PM]
      ZE: [ZE, ZE, ZE]
      PS: [NS, NS, NM]
      PB: [NM, NB, NB]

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
