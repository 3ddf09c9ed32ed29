# Written by flcgen 0.1.0 from /usr/share/doc/fuzzylite/examples/hybrid/ObstacleAvoidance.fll.
# Edited for the firmware tests: each default set to a number in its range (firmware cannot return
# NaN) and fixed_point.tolerance_lsb 16 (no table within 4096 bytes reaches the default 1 LSB).
flcgen: 1
name: ObstacleAvoidance
prefix: ObstacleAvoidance
tolerance: 1e-06

inputs:
  - name: obstacle
    lock_range: false
    range: [0, 1]
    terms:
      - {name: left, shape: left_shoulder, points: [0, 1]}
      - {name: right, shape: right_shoulder, points: [0, 1]}

outputs:
  -
    name: mSteer
    type: mamdani
    range: [0, 1]
    default: 0.5
    defuzzification: centroid
    aggregation: max
    resolution: 100
    sampling: midpoint
    terms:
      - {name: left, shape: left_shoulder, points: [0, 1]}
      - {name: right, shape: right_shoulder, points: [0, 1]}
  -
    name: tsSteer
    type: constant
    range: [0, 1]
    default: 0.5
    defuzzification: weighted_average
    aggregation: max
    terms: {left: 0.333, right: 0.666}

rule_blocks:
  - name: "mamdani"
    and: product
    or: max
    implication: product
    rules:
      list:
        - {if: {obstacle: left}, then: {mSteer: right}}
        - {if: {obstacle: right}, then: {mSteer: left}}
  - name: "takagiSugeno"
    and: product
    or: max
    implication: min
    rules:
      list:
        - {if: {obstacle: left}, then: {tsSteer: right}}
        - {if: {obstacle: right}, then: {tsSteer: left}}

fixed_point: {tolerance_lsb: 16}

conventions:
  heading_error: robot_minus_target
  omega: counterclockwise_positive

control_period_s: 0.01
