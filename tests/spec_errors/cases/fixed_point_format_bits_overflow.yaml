# expect: fixed_point.output: expected integer and fraction bits that add up to 15 (16-bit signed), got 'Q99999999999.1'
# at: 22:11
# A bit count too large for an int (it escaped as std::stoi's out_of_range, without a position).
name: one_input
inputs:
  - name: heading_error
    role: heading_error
    range: [-3.141592653589793, 3.141592653589793]
    terms:
      partition: {names: [L, Z, R], peaks: [-3.141592653589793, 0.0, 3.141592653589793]}
output:
  name: omega
  range: [-5.0, 5.0]
  terms: {L: -5.0, Z: 0.0, R: 5.0}
rules:
  list:
    - {if: {heading_error: L}, then: R}
    - {if: {heading_error: Z}, then: Z}
    - {if: {heading_error: R}, then: L}
robot: {wheel_radius_m: 0.075, track_width_m: 0.40, wheel_speed_limit_radps: 30.0}
fixed_point:
  output: Q99999999999.1
