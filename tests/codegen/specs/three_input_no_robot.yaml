# specs/examples/three_input_cross_track.yaml without its robot and guidance: the firmware tests'
# 3-input controller on the generic templates (no kinematics, the step returns omega alone).
# Oracle example (c): three inputs, rules as a list covering all 3 x 2 x 3 combinations.
#
# Adds the cross-track error (the robot's signed distance from the path, positive to the left of
# it) to heading error and velocity: the robot turns towards the path as well as towards the
# look-ahead point, and harder when fast. Each rule's strength follows -(heading term +
# cross-track term), one step stronger for FAST. Product AND over three partitions, so the
# surface is trilinear between the peaks; every combination has a rule, so flcgen::Engine takes
# its dense path with three inputs.
# Not for `flcgen simulate`: the simulator feeds heading error and velocity only, and
# cross_track_error has no role it knows.
flcgen: 1
name: three_input_cross_track
prefix: tct
description: Heading, velocity and cross-track error; product AND; 18 rules as a list

inputs:
  - name: heading_error
    unit: rad
    role: heading_error
    range: [-3.141592653589793, 3.141592653589793]
    terms:
      partition:
        names: [N, Z, P]
        peaks: [-1.0, 0.0, 1.0]
  - name: velocity
    unit: m/s
    role: velocity
    range: [0.0, 1.5]
    terms:
      partition:
        names: [SLOW, FAST]
        peaks: [0.3, 1.2]
  - name: cross_track_error
    unit: m
    role: none
    range: [-1.0, 1.0]
    terms:
      partition:
        names: [RIGHT_OF_PATH, ON_PATH, LEFT_OF_PATH]
        peaks: [-0.5, 0.0, 0.5]

output:
  name: omega
  unit: rad/s
  type: constant
  range: [-3.0, 3.0]
  default: 0.0
  terms: {NB: -3.0, NM: -1.5, NS: -0.5, ZE: 0.0, PS: 0.5, PM: 1.5, PB: 3.0}

inference:
  and: product
  defuzzification: weighted_average

rules:
  list:
    - {if: {heading_error: N, velocity: SLOW, cross_track_error: RIGHT_OF_PATH}, then: PM}
    - {if: {heading_error: N, velocity: SLOW, cross_track_error: ON_PATH}, then: PS}
    - {if: {heading_error: N, velocity: SLOW, cross_track_error: LEFT_OF_PATH}, then: ZE}
    - {if: {heading_error: N, velocity: FAST, cross_track_error: RIGHT_OF_PATH}, then: PB}
    - {if: {heading_error: N, velocity: FAST, cross_track_error: ON_PATH}, then: PM}
    - {if: {heading_error: N, velocity: FAST, cross_track_error: LEFT_OF_PATH}, then: ZE}
    - {if: {heading_error: Z, velocity: SLOW, cross_track_error: RIGHT_OF_PATH}, then: PS}
    - {if: {heading_error: Z, velocity: SLOW, cross_track_error: ON_PATH}, then: ZE}
    - {if: {heading_error: Z, velocity: SLOW, cross_track_error: LEFT_OF_PATH}, then: NS}
    - {if: {heading_error: Z, velocity: FAST, cross_track_error: RIGHT_OF_PATH}, then: PM}
    - {if: {heading_error: Z, velocity: FAST, cross_track_error: ON_PATH}, then: ZE}
    - {if: {heading_error: Z, velocity: FAST, cross_track_error: LEFT_OF_PATH}, then: NM}
    - {if: {heading_error: P, velocity: SLOW, cross_track_error: RIGHT_OF_PATH}, then: ZE}
    - {if: {heading_error: P, velocity: SLOW, cross_track_error: ON_PATH}, then: NS}
    - {if: {heading_error: P, velocity: SLOW, cross_track_error: LEFT_OF_PATH}, then: NM}
    - {if: {heading_error: P, velocity: FAST, cross_track_error: RIGHT_OF_PATH}, then: ZE}
    - {if: {heading_error: P, velocity: FAST, cross_track_error: ON_PATH}, then: NM}
    - {if: {heading_error: P, velocity: FAST, cross_track_error: LEFT_OF_PATH}, then: NB}

conventions:
  heading_error: robot_minus_target
  omega: counterclockwise_positive

control_period_s: 0.01

