# tests/fpga: specs/nguyen_vu_2021.yaml on a uniform grid (cells of 2^11 and 2^10 codes). The
# Verilog backend with 2 inputs on shift-and-mask cells.
flcgen: 1
name: nguyen_vu_2021_uniform
prefix: nvu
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
  output: Q3.12
  wheel_speed: Q5.10
  grid: uniform
  uniform_cell_bits: {heading_error: 11, velocity: 10}
  tolerance_lsb: 1.0
