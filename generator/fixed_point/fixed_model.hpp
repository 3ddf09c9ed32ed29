// The host model of flcgen's fixed-point controller: the integer arithmetic of the generated C,
// written a second time, generically and independently, in C++. The simulator runs it in closed
// loop (`flcgen simulate --controller fixed`), `flcgen verify` checks the emitted C against it bit
// for bit, and `flcgen generate` copies the part between the markers into <prefix>_flc_model.hpp
// so users can drop the same model into their own host simulations.
//
// Arithmetic, in full (every rounding is "half up": floor(x / 2^s + 1/2), arithmetic shifts):
//   1. Each input code is clamped to [min_code, max_code].
//   2. Its cell c and fraction t with F fraction bits, F = 17 on axis 0 of a 2- or 3-input
//      controller and F = 16 otherwise (t runs from 0 to 2^F):
//        uniform grid: d = x - min_code; c = d >> s; t = (d & (2^s - 1)) << (F - s)
//        knots grid:   c = cell_of_bin[(x - min_code) >> bin_shift]; if (x > knot[c + 1]) ++c;
//                      t = ((x - knot[c]) * reciprocal[c] + 2^(S - F - 1)) >> (S - F)  (64-bit),
//                      reciprocal[c] = round(2^S / (knot[c + 1] - knot[c])), S = reciprocal_shift
//   3. Interpolation, from the last axis to the first, each stage a weighted sum
//      p * (2^F - t) + q * t of the two neighbours along that axis:
//        last axis: exact in 32 bits (a convex combination of 16-bit values, scaled by 2^16);
//        a middle axis (3 inputs): exact in 64 bits, then rounded back to a scale of 2^16;
//        axis 0: exact in 64 bits (scale 2^33), omega = (s + 2^32) >> 33;
//        one input: omega = (a + 2^15) >> 16.
//      A convex combination of table entries needs no saturation.
//   4. wheel_right = (v * velocity_gain + omega * omega_gain + 2^(g - 1)) >> g,
//      wheel_left  = (v * velocity_gain - omega * omega_gain + 2^(g - 1)) >> g, each clamped to
//      [-wheel_limit_code, wheel_limit_code]; v is the unclamped velocity code.
#pragma once

#include <algorithm>
#include <cstdint>

namespace flcgen::fixed {
// FLCGEN-MODEL-BEGIN
struct Axis {
  std::int32_t min_code, max_code;
  int knot_count;
  const std::int32_t* knots;           // knot_count codes, knots[0] = min_code
  const std::uint32_t* reciprocals;    // knots grid: knot_count - 1 entries
  int reciprocal_shift;                // knots grid: S
  int bin_shift;                       // knots grid
  const std::uint8_t* cell_of_bin;     // knots grid: ((max_code - min_code) >> bin_shift) + 1 entries
  int cell_shift;                      // uniform grid: s; -1 for the knots grid
  int stride;                          // table elements between neighbouring knots of this axis
};

struct Kinematics {
  int velocity_axis;  // index of the velocity input, or -1 when the velocity is a separate argument
  std::int32_t velocity_gain, omega_gain;
  int gain_shift;
  std::int32_t wheel_limit_code;
};

struct Controller {
  int axis_count;  // 1 to 3
  const Axis* axes;
  const std::int16_t* table;
  std::int32_t output_min_code, output_max_code;
  Kinematics kinematics;
};

struct Output {
  std::int16_t omega, wheel_left, wheel_right;
};

struct Cell {
  int index;
  std::int64_t fraction;  // 0 .. 2^F
};

inline int fraction_bits(const Controller& controller, int axis) {
  return axis == 0 && controller.axis_count > 1 ? 17 : 16;
}

inline Cell locate(const Axis& axis, std::int32_t code, int fraction_bits) {
  const std::int32_t x = std::clamp(code, axis.min_code, axis.max_code);
  const std::int32_t d = x - axis.min_code;
  if (axis.cell_shift >= 0) {
    const std::int32_t mask = (std::int32_t{1} << axis.cell_shift) - 1;
    return {d >> axis.cell_shift, std::int64_t{d & mask} << (fraction_bits - axis.cell_shift)};
  }
  int c = axis.cell_of_bin[d >> axis.bin_shift];
  if (x > axis.knots[c + 1]) ++c;
  const std::uint64_t offset = static_cast<std::uint64_t>(x - axis.knots[c]);
  const int shift = axis.reciprocal_shift - fraction_bits;
  const std::uint64_t t = (offset * axis.reciprocals[c] + (std::uint64_t{1} << (shift - 1))) >> shift;
  return {c, static_cast<std::int64_t>(t)};
}

// Weighted sum of the neighbours along one axis: p * (2^F - t) + q * t.
inline std::int64_t blend(std::int64_t p, std::int64_t q, const Cell& cell, int fraction_bits) {
  return p * ((std::int64_t{1} << fraction_bits) - cell.fraction) + q * cell.fraction;
}

inline std::int16_t omega_code(const Controller& controller, const std::int16_t* codes) {
  const int n = controller.axis_count;
  Cell cells[3];
  int base = 0;
  for (int a = 0; a < n; ++a) {
    cells[a] = locate(controller.axes[a], codes[a], fraction_bits(controller, a));
    base += cells[a].index * controller.axes[a].stride;
  }
  // values[k]: the corners' partial interpolations, reduced axis by axis from the last one.
  std::int64_t values[8];
  for (int corner = 0; corner < (1 << n); ++corner) {
    int offset = base;
    for (int a = 0; a < n; ++a)
      if ((corner >> (n - 1 - a)) & 1) offset += controller.axes[a].stride;
    values[corner] = controller.table[offset];
  }
  for (int a = n - 1; a >= 0; --a) {
    const int remaining = 1 << a;  // corners left after reducing axis a
    for (int k = 0; k < remaining; ++k) {
      std::int64_t v = blend(values[2 * k], values[2 * k + 1], cells[a], fraction_bits(controller, a));
      if (a > 0 && a < n - 1) v = (v + (std::int64_t{1} << 15)) >> 16;  // a middle axis: back to 2^16
      values[k] = v;
    }
  }
  const int final_shift = n == 1 ? 16 : 33;
  return static_cast<std::int16_t>((values[0] + (std::int64_t{1} << (final_shift - 1))) >> final_shift);
}

inline Output step(const Controller& controller, const std::int16_t* codes, std::int16_t separate_velocity_code) {
  const Kinematics& k = controller.kinematics;
  const std::int16_t omega = omega_code(controller, codes);
  const std::int32_t v = k.velocity_axis >= 0 ? codes[k.velocity_axis] : separate_velocity_code;
  const std::int32_t forward = v * k.velocity_gain, turn = omega * k.omega_gain;
  const std::int32_t half = std::int32_t{1} << (k.gain_shift - 1);
  const auto wheel = [&](std::int32_t scaled) {
    return static_cast<std::int16_t>(std::clamp((scaled + half) >> k.gain_shift, -k.wheel_limit_code, k.wheel_limit_code));
  };
  return {omega, wheel(forward - turn), wheel(forward + turn)};
}
// FLCGEN-MODEL-END
// FLCGEN-MODEL-WIDE-BEGIN
// omega_code for 4 to 8 inputs (the generic firmware, no kinematics): the same stages, with room
// for 2^8 corners; every axis between the first and the last is a middle axis.
inline std::int16_t wide_code(const Controller& controller, const std::int16_t* codes) {
  const int n = controller.axis_count;
  Cell cells[8];
  int base = 0;
  for (int a = 0; a < n; ++a) {
    cells[a] = locate(controller.axes[a], codes[a], fraction_bits(controller, a));
    base += cells[a].index * controller.axes[a].stride;
  }
  std::int64_t values[256];
  for (int corner = 0; corner < (1 << n); ++corner) {
    int offset = base;
    for (int a = 0; a < n; ++a)
      if ((corner >> (n - 1 - a)) & 1) offset += controller.axes[a].stride;
    values[corner] = controller.table[offset];
  }
  for (int a = n - 1; a >= 0; --a) {
    for (int k = 0; k < (1 << a); ++k) {
      std::int64_t v = blend(values[2 * k], values[2 * k + 1], cells[a], fraction_bits(controller, a));
      if (a > 0 && a < n - 1) v = (v + (std::int64_t{1} << 15)) >> 16;
      values[k] = v;
    }
  }
  return static_cast<std::int16_t>((values[0] + (std::int64_t{1} << 32)) >> 33);
}
// FLCGEN-MODEL-WIDE-END
}  // namespace flcgen::fixed
