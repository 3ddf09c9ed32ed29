# The fuzzy PI of thermal_dead_time.yaml (the same 5 x 5 diagonal table on scaled error and change
# of error, an increment the loop integrates) at a 10 ms period, for a DC motor's speed
# (loops/dc_motor_speed.yaml): the armature-voltage-driven motor of docs/plants.md as a
# two-state state-space model. Run it with
#   flcgen simulate specs/examples/dc_motor_speed.yaml --loop specs/examples/loops/dc_motor_speed.yaml
flcgen: 1
name: dc_motor_speed
prefix: dcm
description: Fuzzy PI on error and change of error; 5 x 5 rules, Sugeno output

inputs:
  - name: error
    unit: scaled
    range: [-1.0, 1.0]
    terms:
      partition:
        names: [NB, NS, ZE, PS, PB]
        peaks: [-1.0, -0.5, 0.0, 0.5, 1.0]
  - name: change_of_error
    unit: scaled
    range: [-1.0, 1.0]
    terms:
      partition:
        names: [NB, NS, ZE, PS, PB]
        peaks: [-1.0, -0.5, 0.0, 0.5, 1.0]

output:
  name: du
  unit: scaled
  type: constant
  range: [-1.0, 1.0]
  default: 0.0
  terms: {NB: -1.0, NM: -0.6666666666666666, NS: -0.3333333333333333, ZE: 0.0, PS: 0.3333333333333333,
          PM: 0.6666666666666666, PB: 1.0}

inference:
  and: product
  defuzzification: weighted_average

rules:
  matrix:
    rows: error
    columns: change_of_error
    column_terms: [NB, NS, ZE, PS, PB]
    table:
      NB: [NB, NB, NM, NS, ZE]
      NS: [NB, NM, NS, ZE, PS]
      ZE: [NM, NS, ZE, PS, PM]
      PS: [NS, ZE, PS, PM, PB]
      PB: [ZE, PS, PM, PB, PB]

control_period_s: 0.01
