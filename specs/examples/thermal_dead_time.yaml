# A fuzzy PI controller (issue 12): inputs the scaled error and change of error, output a scaled
# increment of the command, which the loop integrates (u_k = sat(u_k-1 + GU du_k), anti-windup by
# clamping). The rule base is the usual diagonal table: du grows with e + de, so near zero it is a
# linear PI, du = (2/3)(e + de) for e and de inside the middle peaks, and it saturates at the
# outer terms. Five triangular terms per input as a partition with product AND make the surface
# bilinear between the peaks; the output is Sugeno with seven constants.
#
# The spec is plant-free: the scaling gains, the filter on the change of error and the actuator
# limits are in the loop file (loops/thermal_dead_time.yaml), which wires it to a first-order
# process with dead time. Run it with
#   flcgen simulate specs/examples/thermal_dead_time.yaml --loop specs/examples/loops/thermal_dead_time.yaml
flcgen: 1
name: thermal_dead_time
prefix: tdt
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

control_period_s: 1.0
