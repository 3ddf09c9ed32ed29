# expect: inference.aggregation: expected one of max, probabilistic, bounded_sum, drastic_sum, einstein_sum, hamacher_sum, nilpotent_maximum, normalized_sum, sum, got 'min'
# at: 43:16
flcgen: 1
name: mamdani_smooth
prefix: ms
description: Mamdani controller on smooth sets, product implication, sum aggregation, bisector

inputs:
  - name: heading_error
    unit: rad
    role: heading_error
    range: [-2.0, 2.0]
    terms:
      - {name: LEFT, shape: z_shape, start: -1.6, end: 0.1}
      - {name: MID, shape: bell, center: 0.0, width: 0.5, slope: 1.5}
      - {name: RIGHT, shape: s_shape, start: -0.1, end: 1.6}
  - name: velocity
    unit: m/s
    role: velocity
    range: [0.0, 1.5]
    terms:
      - {name: SLOW, shape: sigmoid, inflection: 0.45, slope: -10.0}
      - {name: CRUISE, shape: pi_shape, bottom_left: 0.2, top_left: 0.6, top_right: 0.9, bottom_right: 1.3}
      - {name: FAST, shape: sigmoid, inflection: 1.05, slope: 10.0}

output:
  name: omega
  unit: rad/s
  type: mamdani
  range: [-4.0, 4.0]
  default: 0.0
  terms:
    - {name: HARD_L, shape: gaussian2, left_mean: 2.5, left_sigma: 0.6, right_mean: 4.0, right_sigma: 0.3}
    - {name: SOFT_L, shape: gaussian, mean: 1.2, sigma: 0.5}
    - {name: STRAIGHT, shape: bell, center: 0.0, width: 0.6, slope: 2.0}
    - {name: SOFT_R, shape: sigmoid_difference, left: -2.0, rising: 5.0, falling: 5.0, right: -0.4}
    - {name: HARD_R, shape: sigmoid_product, left: -4.5, rising: 6.0, falling: -4.0, right: -2.5}

inference:
  and: min
  or: max
  implication: product
  aggregation: min
  defuzzification: bisector
  resolution: 200
  sampling: midpoint

rules:
  list:
    - {if: {heading_error: LEFT, velocity: SLOW}, then: SOFT_L}
    - {if_any: {heading_error: LEFT, velocity: FAST}, then: HARD_L}
    - {if: {heading_error: MID}, then: STRAIGHT}
    - {if: {heading_error: RIGHT, velocity: SLOW}, then: SOFT_R}
    - {if: {heading_error: RIGHT, velocity: CRUISE}, then: SOFT_R}
    - {if: {heading_error: RIGHT, velocity: FAST}, then: HARD_R}
    - {if: {heading_error: LEFT, velocity: CRUISE}, then: SOFT_L}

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
