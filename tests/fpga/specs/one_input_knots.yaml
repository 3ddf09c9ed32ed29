# tests/fpga: specs/examples/one_input_heading.yaml with a triangular partition and product AND,
# so `auto` picks the knots grid. The Verilog backend with 1 input on knots, and the velocity of
# the kinematics as a separate port (no input has the velocity role).
flcgen: 1
name: one_input_knots
prefix: oik
description: Omega from heading error alone; five rules

inputs:
  - name: heading_error
    unit: rad
    role: heading_error
    range: [-3.141592653589793, 3.141592653589793]
    terms:
      partition:
        names: [NB, NS, ZE, PS, PB]
        peaks: [-1.2, -0.5, 0.0, 0.5, 1.2]

output:
  name: omega
  unit: rad/s
  type: constant
  range: [-3.0, 3.0]
  default: 0.0
  terms: {NB: -3.0, NS: -1.0, ZE: 0.0, PS: 1.0, PB: 3.0}

inference:
  and: product
  defuzzification: weighted_average

rules:
  list:
    - {if: {heading_error: NB}, then: PB}
    - {if: {heading_error: NS}, then: PS}
    - {if: {heading_error: ZE}, then: ZE}
    - {if: {heading_error: PS}, then: NS}
    - {if: {heading_error: PB}, then: NB}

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
