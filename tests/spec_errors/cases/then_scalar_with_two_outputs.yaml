# expect: rules.list[1].then: expected a mapping of output to term ('then: {push: ...}'): the spec has 2 outputs
# at: 41:52
flcgen: 1
name: two_outputs
description: Two inputs, a Sugeno and a Mamdani output, hedges, weights and an expression rule

inputs:
  - name: error
    range: [-1.0, 1.0]
    terms:
      partition: {names: [NEG, ZERO, POS], peaks: [-1.0, 0.0, 1.0]}
  - name: rate
    range: [-1.0, 1.0]
    terms:
      - {name: FALLING, shape: left_shoulder, points: [-0.5, 0.0]}
      - {name: STEADY, shape: discrete, xy: [[-0.5, 0.0], [0.0, 1.0], [0.5, 0.0]]}
      - {name: RISING, shape: right_shoulder, points: [0.0, 0.5]}

outputs:
  - name: push
    type: constant
    range: [-1.0, 1.0]
    default: 0.0
    terms: {LEFT: -1.0, NONE: 0.0, RIGHT: 1.0}
  - name: alarm
    type: mamdani
    range: [0.0, 1.0]
    default: nan
    terms:
      - {name: QUIET, shape: triangle, points: [0.0, 0.0, 0.5]}
      - {name: LOUD, shape: triangle, points: [0.5, 1.0, 1.0]}

inference:
  and: min
  or: max
  implication: min

rules:
  list:
    - {if: {error: NEG}, then: {push: RIGHT, alarm: QUIET}}
    - {if: {error: ZERO, rate: very STEADY}, then: NONE}
    - {if: {error: ZERO, rate: any}, then: {push: NONE}, weight: 0.1}
    - {if: {error: POS}, then: {push: LEFT, alarm: QUIET}, weight: 0.5}
    - {when: "(error is NEG or error is POS) and rate is not STEADY", then: {alarm: LOUD}}
