# Written by flcgen 0.1.0 from /usr/share/doc/fuzzylite/examples/takagi-sugeno/octave/sugeno_tip_calculator.fll.
# Edited for the firmware tests: each default set to a number in its range (firmware cannot return
# NaN) and fixed_point.tolerance_lsb 16 (no table within 4096 bytes reaches the default 1 LSB).
flcgen: 1
name: sugeno_tip_calculator
prefix: sugeno_tip_calculator
tolerance: 1e-06

inputs:
  - name: FoodQuality
    lock_range: false
    range: [1, 10]
    terms:
      - {name: Bad, shape: trapezoid, points: [0, 1, 3, 7]}
      - {name: Good, shape: trapezoid, points: [3, 7, 10, 11]}
  - name: Service
    lock_range: false
    range: [1, 10]
    terms:
      - {name: Bad, shape: trapezoid, points: [0, 1, 3, 7]}
      - {name: Good, shape: trapezoid, points: [3, 7, 10, 11]}

outputs:
  -
    name: CheapTip
    type: constant
    range: [5, 25]
    default: 15
    defuzzification: weighted_average
    terms: {Low: 10, Medium: 15, High: 20}
  -
    name: AverageTip
    type: constant
    range: [5, 25]
    default: 15
    defuzzification: weighted_average
    terms: {Low: 10, Medium: 15, High: 20}
  -
    name: GenerousTip
    type: constant
    range: [5, 25]
    default: 15
    defuzzification: weighted_average
    terms: {Low: 10, Medium: 15, High: 20}

inference:
  and: einstein_product
  or: max

rules:
  list:
    - {if: {FoodQuality: "extremely Bad", Service: "extremely Bad"}, then: {CheapTip: "extremely Low", AverageTip: "very Low", GenerousTip: Low}}
    - {if: {FoodQuality: Good, Service: "extremely Bad"}, then: {CheapTip: Low, AverageTip: Low, GenerousTip: Medium}}
    - {if: {FoodQuality: "very Good", Service: "very Bad"}, then: {CheapTip: Low, AverageTip: Medium, GenerousTip: High}}
    - {if: {FoodQuality: Bad, Service: Bad}, then: {CheapTip: Low, AverageTip: Low, GenerousTip: Medium}}
    - {if: {FoodQuality: Good, Service: Bad}, then: {CheapTip: Low, AverageTip: Medium, GenerousTip: High}}
    - {if: {FoodQuality: "extremely Good", Service: Bad}, then: {CheapTip: Low, AverageTip: Medium, GenerousTip: "very High"}}
    - {if: {FoodQuality: Bad, Service: Good}, then: {CheapTip: Low, AverageTip: Medium, GenerousTip: High}}
    - {if: {FoodQuality: Good, Service: Good}, then: {CheapTip: Medium, AverageTip: Medium, GenerousTip: "very High"}}
    - {if: {FoodQuality: "very Bad", Service: "very Good"}, then: {CheapTip: Low, AverageTip: Medium, GenerousTip: High}}
    - {if: {FoodQuality: "very very Good", Service: "very very Good"}, then: {CheapTip: High, AverageTip: "very High", GenerousTip: "extremely High"}}

fixed_point: {tolerance_lsb: 16}

conventions:
  heading_error: robot_minus_target
  omega: counterclockwise_positive

control_period_s: 0.01
