# Oracle and code-generation example (e): a Mamdani heading controller, centroid defuzzification.
#
# The inputs are the paper's kind of terms (a partition of the heading error, shoulders and a
# trapezoid on the velocity); the output's terms are fuzzy sets over omega's range instead of
# constants: shoulders at the ends, triangles and a trapezoid (ZE) inside. Each rule's strength
# (product AND) scales its set (product implication), the scaled sets are added (sum
# aggregation) and the result is the centroid of the aggregate sampled at 100 midpoints of
# omega's range, fuzzylite's rule. With product and sum the centroid is a smooth function of the
# rule strengths (sum_r w_r M_r / sum_r w_r A_r, M and A each set's sampled moment and area), so
# `flcgen generate` with `grid: auto` refines its knots to a small table within 16 LSB; min
# implication and max aggregation put a kink wherever a cut level crosses a sampled degree and
# need far larger tables (docs/spec.md#mamdani-inference; tests/oracle runs both, and the other
# defuzzifiers). Signs as in specs/nguyen_vu_2021.yaml: a positive heading error turns the robot
# clockwise.
flcgen: 1
name: mamdani_heading
prefix: mh
description: Mamdani heading controller, product implication, sum aggregation, centroid

inputs:
  - name: heading_error
    unit: rad
    role: heading_error
    range: [-3.141592653589793, 3.141592653589793]
    terms:
      partition:
        names: [NB, NS, ZE, PS, PB]
        peaks: [-1.5, -0.5, 0.0, 0.5, 1.5]
  - name: velocity
    unit: m/s
    role: velocity
    range: [0.0, 1.5]
    terms:
      - {name: SLOW, shape: left_shoulder, points: [0.2, 0.6]}
      - {name: MED, shape: trapezoid, points: [0.2, 0.6, 0.8, 1.2]}
      - {name: FAST, shape: right_shoulder, points: [0.8, 1.2]}

output:
  name: omega
  unit: rad/s
  type: mamdani
  range: [-5.0, 5.0]
  default: 0.0
  terms:
    - {name: NB, shape: left_shoulder, points: [-5.0, -3.0]}
    - {name: NS, shape: triangle, points: [-3.5, -1.5, 0.0]}
    - {name: ZE, shape: trapezoid, points: [-1.0, -0.25, 0.25, 1.0]}
    - {name: PS, shape: triangle, points: [0.0, 1.5, 3.5]}
    - {name: PB, shape: right_shoulder, points: [3.0, 5.0]}

inference:
  and: product
  implication: product
  aggregation: sum
  defuzzification: centroid
  resolution: 100
  sampling: midpoint

rules:
  matrix:
    rows: heading_error
    columns: velocity
    column_terms: [SLOW, MED, FAST]
    table:
      NB: [PS, PB, PB]
      NS: [PS, PS, PS]
      ZE: [ZE, ZE, ZE]
      PS: [NS, NS, NS]
      PB: [NS, NB, NB]

conventions:
  heading_error: robot_minus_target
  omega: counterclockwise_positive

robot:
  wheel_radius_m: 0.075
  track_width_m: 0.40
  wheel_speed_limit_radps: 30.0

control_period_s: 0.01

fixed_point:
  grid: auto
  tolerance_lsb: 16

guidance:
  lookahead_time_s: 0.5
  lookahead_distance_m: 0.0
