# expect: fixed_point.output: expected integer and fraction bits that add up to 15 (16-bit signed), got 'Q99999999999.0'
# at: 113:11
# The controller of Nguyen & Vu (2021), "Mobile Robot Motion Control Using a Combination of
# Fuzzy Logic Method and Kinematic Model": Tables 1 and 2 verbatim.
#
# What the paper does not give, and what we chose:
# - Fig. 4 (the breakpoints) is not available. Both inputs use triangular partitions (neighbouring
#   triangles that sum to one, shoulders at the ends), so with product AND the control surface is
#   exactly bilinear between the peaks: that is what makes the knots lookup table exact.
#   Heading error peaks are dense near zero, where the robot spends its time, and reach the
#   range limits at +-pi (a wrapped angle cannot be larger). Velocity peaks sit on the paper's
#   test speeds (S = 0.3, M = 0.6, VF = 1.2 m/s) with F between them.
# - Sign convention: heading error = wrap(robot heading - bearing to the look-ahead point), omega
#   positive counterclockwise. Then VBL (target far to the left, error very negative) gives a
#   positive, left-turning omega, as Table 2 prints, and the loop is stable.
# - The robot: the paper's STM32F407 platform is not dimensioned; we take a wheel radius of 75 mm,
#   a track of 0.40 m and a wheel-speed limit of 30 rad/s (2.25 m/s at the rim).
# - Table 2's cell (VBL, VF) -> VBL turns the robot the other way from every other cell of its
#   row. We keep it as printed; `flcgen check` warns about it.
flcgen: 1
name: nguyen_vu_2021
prefix: nv
description: Fuzzy heading controller of Nguyen & Vu (2021), Tables 1 and 2

inputs:
  - name: heading_error
    unit: rad
    role: heading_error
    range: [-3.141592653589793, 3.141592653589793]
    terms:
      partition:
        names: [VBL, BL, L, SL, Z, SR, R, BR, VBR]
        peaks: [-3.141592653589793, -1.2, -0.6, -0.25, 0.0, 0.25, 0.6, 1.2, 3.141592653589793]
  - name: velocity
    unit: m/s
    role: velocity
    range: [0.0, 1.5]
    terms:
      partition:
        names: [VS, S, M, F, VF]
        peaks: [0.0, 0.3, 0.6, 0.9, 1.2]

output:
  name: omega
  unit: rad/s
  type: constant
  range: [-5.0, 5.0]
  default: 0.0
  terms: {VBL: -5.0, BL: -3.0, L: -1.75, SL: -0.5, Z: 0.0, SR: 0.5, R: 1.75, BR: 3.0, VBR: 5.0}

inference:
  and: product
  defuzzification: weighted_average

rules:
  matrix:
    rows: heading_error
    columns: velocity
    column_terms: [VS, S, M, F, VF]
    table:
      VBL: [BR, VBR, VBR, VBR, VBL]
      BL:  [BR, BR,  VBR, VBR, VBR]
      L:   [R,  R,   BR,  BR,  BR]
      SL:  [SR, SR,  R,   R,   R]
      Z:   [Z,  Z,   Z,   Z,   Z]
      SR:  [SL, SL,  L,   L,   L]
      R:   [L,  L,   BL,  BL,  BL]
      BR:  [BL, BL,  VBL, VBL, VBL]
      VBR: [BL, VBL, VBL, VBL, VBL]

conventions:
  heading_error: robot_minus_target
  omega: counterclockwise_positive

robot:
  wheel_radius_m: 0.075
  track_width_m: 0.40
  wheel_speed_limit_radps: 30.0

control_period_s: 0.01

guidance:
  lookahead_distance_m: 0.0
  lookahead_time_s: 0.5
  lookahead_time_slope_s_per_mps: 0.0

# What `flcgen tune` may move (docs/tuning.md). The heading-error breakpoints stay mirror images
# about zero, as Table 2 is antisymmetric; the velocity breakpoints move freely between 0 and
# 1.2 m/s; the output constants keep their order and antisymmetry, and the look-ahead is free.
tuning:
  breakpoints:
    heading_error: {symmetric: true}
    velocity: {}
  output: {symmetric: true, scale: [0.5, 1.0]}
  lookahead_time_s: [0.05, 1.5]
  lookahead_distance_m: [0.0, 0.5]
  lookahead_time_slope_s_per_mps: [0.0, 1.0]
  min_gap: 0.02
  objective:
    speeds_mps: [0.3, 0.6, 1.2]
    plant: ideal
    combine: minimax
    weights: {x: 1, y: 1, v: 0, omega: 1}
  algorithm: GN_ISRES+LN_SBPLX
  max_evals: 3000
  seed: 1

# Formats and grid of the generated firmware (docs/fixed_point.md). With product AND over
# partitions the surface is exactly bilinear between the breakpoints, so `auto` picks the knots
# grid; the formats are the finest 16-bit Q formats that hold each range.
fixed_point:
  inputs: {heading_error: Q2.13, velocity: Q1.14}
  output: Q99999999999.0
  wheel_speed: Q5.10
  grid: auto
  tolerance_lsb: 1.0
