# expect: term 'TURN_L' of output 'omega': over the inputs' ranges it spans [1e+308, 1e+308]; expected values within +-1e150, which rule strengths can weigh and sum without overflow
# at: 43:14
# Oracle example (d): first-order (linear) Sugeno consequents, the sigmoid family and the
# quadratic-spline shapes, and rules joined by OR.
#
# The heading error has a falling sigmoid (NEG), a difference of sigmoids (ZE, MATLAB dsigmf, a
# bump; flcgen and fuzzylite take |.|), a product of a rising and a falling sigmoid (POS, MATLAB
# psigmf) and a rising sigmoid (BIG). The velocity has a Z shape, a Pi
# shape and an S shape. Each consequent is a linear function of both (clamped) inputs, the
# firing strength of an `if_any` rule is the probabilistic OR (a + b - ab), the others use min
# AND, and several rules leave an input out. flcgen::Engine takes its rule-by-rule path.
flcgen: 1
name: sigmoid_linear_or
prefix: slo
description: Linear Sugeno consequents over sigmoid, Z, S and Pi terms, with OR rules

inputs:
  - name: heading_error
    unit: rad
    role: heading_error
    range: [-2.0, 2.0]
    terms:
      - {name: NEG, shape: sigmoid, inflection: -0.6, slope: -6.0}
      - {name: ZE, shape: sigmoid_difference, left: -0.4, rising: 9.0, falling: 9.0, right: 0.4}
      - {name: POS, shape: sigmoid_product, left: 0.2, rising: 8.0, falling: -5.0, right: 1.4}
      - {name: BIG, shape: sigmoid, inflection: 1.2, slope: 4.0}
  - name: velocity
    unit: m/s
    role: velocity
    range: [0.0, 1.5]
    terms:
      - {name: SLOW, shape: z_shape, start: 0.1, end: 0.7}
      - {name: MED, shape: pi_shape, bottom_left: 0.2, top_left: 0.6, top_right: 0.8, bottom_right: 1.3}
      - {name: FAST, shape: s_shape, start: 0.7, end: 1.4}

output:
  name: omega
  unit: rad/s
  type: linear
  range: [-6.0, 6.0]
  default: 0.0
  terms:
    - {name: TURN_L, coefficients: {heading_error: -1.5, velocity: 0.8}, constant: 1e308}
    - {name: HOLD, coefficients: {heading_error: -0.5, velocity: 0.0}, constant: 0.0}
    - {name: TURN_R, coefficients: {heading_error: -2.0, velocity: -1.0}, constant: -0.25}
    - {name: HARD_R, coefficients: {heading_error: -1.0, velocity: -0.5}, constant: -3.0}

inference:
  and: min
  or: probabilistic
  defuzzification: weighted_average

rules:
  list:
    - {if: {heading_error: NEG}, then: TURN_L}
    - {if: {heading_error: ZE, velocity: SLOW}, then: HOLD}
    - {if_any: {heading_error: ZE, velocity: MED}, then: HOLD}
    - {if: {heading_error: POS, velocity: SLOW}, then: TURN_R}
    - {if_any: {heading_error: POS, velocity: FAST}, then: TURN_R}
    - {if: {heading_error: BIG}, then: HARD_R}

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
