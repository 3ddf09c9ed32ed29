// The float baseline: the same controller as <prefix>_flc.c, evaluated directly in single-precision
// float the way a hand-written or fuzzylite/MATLAB-style generated controller does it (clamp
// the inputs, every term's membership, every rule's AND, the weighted average with a division,
// then the kinematics and saturation in float). It is what the lookup table is measured against:
// instruction count, cycles, size and accuracy (`flcgen verify`); it is not meant for firmware.
//
// Renders templates/flc_float.c.mustache twice: <prefix>_flc_float.h and <prefix>_flc_float.c,
// with
//   void <prefix>_flc_float_step(float <input>..., [float linear_velocity,]
//                                <prefix>_flc_float_output_t *out);
// Inputs in the spec's units; outputs omega (the output's unit) and the wheel speeds (rad/s). The
// code compiles warning-free with -std=c99 -pedantic -Wall -Wextra -Wconversion
// -Wdouble-promotion -Werror (every literal is a float literal).
#pragma once

#include <string>
#include <vector>

#include "emitter/c_emitter.hpp"
#include "spec/spec.hpp"

namespace flcgen {

// Why the float baseline cannot express a spec, or "" when it can: it covers Sugeno controllers
// with constant consequents, the weighted average, AND rules and piecewise-linear terms (smooth
// shapes, linear or Mamdani outputs, weighted_sum and OR rules are not written in float C).
std::string float_baseline_unsupported(const Spec& spec);

// spec_sha256 goes into the banner, as for emit_c_sources. Throws std::invalid_argument with
// float_baseline_unsupported's reason for a spec it cannot express.
std::vector<GeneratedFile> emit_float_baseline(const Spec& spec, const std::string& spec_sha256);

// The C spelling of a float constant: the shortest decimal that reads back as the same float,
// with an `f` suffix ("3.14159274f", "-1.2f", "0.0f").
std::string float_literal(double value);

}  // namespace flcgen
