// The properties, each over the specs of a seed range (random_spec.hpp), so the normal suite and
// the long `exhaustive` run check the same things on more or fewer specs:
//
//   Engine:     a finite output for every finite input (inside the ranges, at their limits, just
//               beyond and as far as +-DBL_MAX); for a constant output with the weighted average
//               and for Mamdani outputs inside the output's range; for linear outputs and the
//               weighted sum (which docs/spec.md leaves unbounded by the range) inside the bound
//               their consequents allow over the input box.
//   Simulate:   the same of every output the closed loop asks for, ideal and realistic plant, and
//               finite tracking metrics.
//   Fixed point (where `generate` accepts the spec): every output code inside the output's codes,
//               for every input code; the integer arithmetic within error_bound_lsb of the exact
//               multilinear interpolation of the float surface at the table's knots (what the
//               bound states); where the resolver calls the knots table exact (product AND over
//               partitions, constant output), within error_bound_lsb of the float engine itself.
//
// A failure names the seed and prints the spec's YAML, which `flcgen check` reads as it is.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "fixed_point/resolved_model.hpp"
#include "fuzzy/engine.hpp"
#include "interop/interop.hpp"
#include "lint/rule_lint.hpp"
#include "property/random_spec.hpp"
#include "simulator/simulator.hpp"
#include "spec/spec_loader.hpp"

namespace flcgen::property {

// What a run went through, for the test's recorded properties and its lower-bound checks.
struct Tally {
  long specs = 0;
  long check_clean = 0;  // `flcgen check` exit 0: no lint error (a coverage gap is one)
  long evaluations = 0;
  long outside_declared_range = 0;  // linear or weighted-sum outputs beyond the output's range
  // Mamdani under fuzzylite's semantics: rules fired but their sets are 0 at every sample (a set
  // between two samples), which fuzzylite defuzzifies as it is: NaN for centroid and bisector.
  long empty_sets = 0;
  long simulated_steps = 0;
  long fixed_accepted = 0, fixed_refused = 0, fixed_exact = 0;
  long fixed_vectors = 0;
  double worst_interpolation_error_over_bound = 0.0;  // max of error / error_bound_lsb
  double worst_exact_error_over_bound = 0.0;
};

// The spec for a seed, through the loader: the YAML spec_to_yaml writes, read by load_spec_text.
// A spec the generator makes but the loader refuses is a failure of one or the other.
inline bool load_random_spec(std::uint64_t seed, const GeneratorOptions& options, Spec& spec, std::string& yaml) {
  yaml = interop::spec_to_yaml(random_spec(seed, options));
  try {
    spec = load_spec_text(yaml, "random_" + std::to_string(seed) + ".yaml");
  } catch (const SpecError& e) {
    ADD_FAILURE() << "seed " << seed << ": the loader refuses a generated spec: " << e.what() << "\n" << yaml;
    return false;
  }
  return true;
}

inline bool check_clean(const Spec& spec) {
  for (const LintFinding& finding : lint_spec(spec))
    if (finding.severity == LintFinding::Severity::kError) return false;
  return true;
}

// Whether the engine promises y in [output.min, output.max]: a weighted average of constants that
// lie in the range, or a Mamdani defuzzification over samples of the range.
inline bool output_bounded_by_range(const Spec& spec) {
  const OutputVariable& out = spec.outputs.front();
  return out.kind == OutputKind::kMamdani ||
         (out.is_constant_sugeno() && out.defuzzifier == Defuzzifier::kWeightedAverage);
}

// [lo, hi] that the Sugeno formula allows: each consequent's extremes over the (clamped) input box,
// combined as a convex combination (weighted average) or a sum of strengths in [0, 1] (weighted
// sum); the default when no rule fires.
inline std::pair<double, double> sugeno_bound(const Spec& spec) {
  std::vector<double> z_lo, z_hi;
  for (const OutputTerm& term : spec.outputs.front().terms) {
    double lo = term.value, hi = term.value;
    if (term.form == OutputTerm::Form::kLinear)
      for (size_t i = 0; i < spec.inputs.size(); ++i) {
        const double a = term.coefficients[i] * spec.inputs[i].min, b = term.coefficients[i] * spec.inputs[i].max;
        lo += std::min(a, b);
        hi += std::max(a, b);
      }
    z_lo.push_back(lo);
    z_hi.push_back(hi);
  }
  double lo = spec.outputs.front().default_value, hi = spec.outputs.front().default_value;
  if (spec.outputs.front().defuzzifier == Defuzzifier::kWeightedAverage) {
    lo = std::min(lo, *std::min_element(z_lo.begin(), z_lo.end()));
    hi = std::max(hi, *std::max_element(z_hi.begin(), z_hi.end()));
  } else {
    double sum_lo = 0.0, sum_hi = 0.0;
    for (const Rule& rule : spec.rules) {
      sum_lo += std::min(0.0, z_lo[static_cast<size_t>(rule.conclusions.front().term)]);
      sum_hi += std::max(0.0, z_hi[static_cast<size_t>(rule.conclusions.front().term)]);
    }
    lo = std::min(lo, sum_lo);
    hi = std::max(hi, sum_hi);
  }
  const double slack = 1e-9 * std::max({1.0, std::abs(lo), std::abs(hi)});
  return {lo - slack, hi + slack};
}

// Inputs to try on one axis: the limits, their neighbours, far outside up to +-DBL_MAX, zeros,
// subnormals, every breakpoint inside the range and its neighbours, and a few inside.
inline std::vector<double> probes(const InputVariable& input, Random& r) {
  const double inf = std::numeric_limits<double>::infinity(), width = input.max - input.min;
  std::vector<double> v = {input.min, input.max, std::nextafter(input.min, -inf), std::nextafter(input.max, inf),
                           input.min - width, input.max + width, -DBL_MAX, DBL_MAX, -1e300, 1e300, 0.0, -0.0,
                           std::numeric_limits<double>::denorm_min(), input.min + 0.5 * width};
  for (const Term& term : input.terms)
    for (int k = 0; k < term.point_count(); ++k) {
      const double p = term.points[static_cast<size_t>(k)];
      for (double x : {std::nextafter(p, -inf), p, std::nextafter(p, inf)})
        if (x >= input.min && x <= input.max) v.push_back(x);
    }
  for (int k = 0; k < 4; ++k) v.push_back(r.uniform(input.min, input.max));
  return v;
}

inline void check_engine(std::uint64_t seed, const Spec& spec, const std::string& yaml, Tally& tally) {
  const Engine engine(spec);
  Random r(seed ^ 0x5eedu);
  const bool bounded = output_bounded_by_range(spec);
  const std::pair<double, double> bound = bounded ? std::pair<double, double>{spec.outputs.front().min, spec.outputs.front().max}
                                                  : sugeno_bound(spec);
  const double lo = bound.first, hi = bound.second;  // clang 14 cannot capture structured bindings
  const size_t n = spec.inputs.size();
  std::vector<std::vector<double>> axis_probes;
  for (const InputVariable& input : spec.inputs) axis_probes.push_back(probes(input, r));
  std::vector<double> x(n);
  int failures = 0;
  const auto evaluate = [&] {
    const double y = engine.evaluate(x.data());
    ++tally.evaluations;
    if (!bounded && (y < spec.outputs.front().min || y > spec.outputs.front().max)) ++tally.outside_declared_range;
    if (std::isfinite(y) && y >= lo && y <= hi) return;
    if (y != y && spec.semantics == Semantics::kFuzzylite && spec.outputs.front().kind == OutputKind::kMamdani) {
      const std::vector<double> set = engine.aggregate(x.data());
      if (std::all_of(set.begin(), set.end(), [](double mu) { return mu == 0.0; })) {
        ++tally.empty_sets;
        return;
      }
    }
    if (++failures > 3) return;
    std::string at;
    for (double v : x) at += (at.empty() ? "" : ", ") + std::to_string(v);
    ADD_FAILURE() << "seed " << seed << " (" << output_kind_name(spec.outputs.front().kind) << ", "
                  << defuzzifier_name(spec.outputs.front().defuzzifier) << "): eval(" << at << ") = " << y
                  << ", expected a finite value in [" << lo << ", " << hi << "]\n"
                  << yaml;
  };
  // Every combination of the extremes, then random picks among all probes.
  const double extremes_of[4] = {-DBL_MAX, 0, 0, DBL_MAX};
  std::vector<int> corner(n, 0);
  for (;;) {
    for (size_t i = 0; i < n; ++i)
      x[i] = corner[i] == 1 ? spec.inputs[i].min : corner[i] == 2 ? spec.inputs[i].max : extremes_of[corner[i]];
    evaluate();
    size_t i = n;
    while (i > 0 && ++corner[i - 1] == 4) corner[--i] = 0;
    if (i == 0) break;
  }
  const int picks = n == 1 ? static_cast<int>(axis_probes[0].size()) : 150;
  for (int k = 0; k < picks; ++k) {
    for (size_t i = 0; i < n; ++i)
      x[i] = n == 1 ? axis_probes[0][static_cast<size_t>(k)]
                    : axis_probes[i][static_cast<size_t>(r.integer(0, static_cast<int>(axis_probes[i].size()) - 1))];
    evaluate();
  }
}

// A short path with both turns and a corner, so every heading error sign and a jump occur.
inline const ReferencePath& property_path() {
  static const ReferencePath path = [] {
    std::vector<PathSegment> segments;
    Eigen::Vector2d at(0.0, 0.0);
    double heading = 0.0, distance = 0.0;
    const auto add = [&](PathSegment::Kind kind, double length_m, double curvature_per_m, double new_heading) {
      heading = new_heading;
      PathSegment segment{kind, at, heading, length_m, curvature_per_m, distance, 0};
      const PathSample end = segment.at(length_m);
      at = end.position;
      heading = end.heading_rad;
      distance += length_m;
      segments.push_back(segment);
    };
    add(PathSegment::Kind::kLine, 1.0, 0.0, 0.0);
    add(PathSegment::Kind::kArc, 0.5 * 3.141592653589793, 1.0, heading);  // a quarter turn left, r = 0.5 m
    add(PathSegment::Kind::kArc, 0.25 * 3.141592653589793, -2.0, heading);
    add(PathSegment::Kind::kLine, 1.0, 0.0, heading + 1.0);  // a corner
    return ReferencePath(std::move(segments));
  }();
  return path;
}

inline void check_simulation(std::uint64_t seed, const Spec& spec, const std::string& yaml, Tally& tally) {
  const Engine engine(spec);
  const bool bounded = output_bounded_by_range(spec);
  const std::pair<double, double> bound = bounded ? std::pair<double, double>{spec.outputs.front().min, spec.outputs.front().max}
                                                  : sugeno_bound(spec);
  const double lo = bound.first, hi = bound.second;  // clang 14 cannot capture structured bindings
  int failures = 0;
  const auto controller = [&](const double* inputs) {
    const double y = engine.evaluate(inputs);
    ++tally.simulated_steps;
    if (y != y && spec.semantics == Semantics::kFuzzylite && spec.outputs.front().kind == OutputKind::kMamdani) {
      const std::vector<double> set = engine.aggregate(inputs);
      if (std::all_of(set.begin(), set.end(), [](double mu) { return mu == 0.0; })) {
        ++tally.empty_sets;  // fuzzylite's NaN (above); the loop goes on with no turn
        return 0.0;
      }
    }
    if (!(std::isfinite(y) && y >= lo && y <= hi) && ++failures <= 3) {
      std::string at;
      for (size_t i = 0; i < spec.inputs.size(); ++i) at += (i ? ", " : "") + std::to_string(inputs[i]);
      ADD_FAILURE() << "seed " << seed << ": in closed loop, controller(" << at << ") = " << y
                    << ", expected a finite value in [" << lo << ", " << hi << "]\n"
                    << yaml;
    }
    return y;
  };
  SimulationOptions options;
  options.speed_mps = seed % 3 == 0 ? 0.3 : seed % 3 == 1 ? 0.8 : 1.4;
  options.plant = seed % 2 == 0 ? PlantKind::kIdeal : PlantKind::kRealistic;
  options.seed = seed;
  const TrackingMetrics m = simulate(spec, controller, property_path(), options);
  for (double metric : {m.rmse_x_m, m.rmse_y_m, m.rmse_v_mps, m.rmse_omega_radps, m.max_position_error_m})
    if (!std::isfinite(metric)) {
      ADD_FAILURE() << "seed " << seed << ": a tracking metric is " << metric << "\n" << yaml;
      break;
    }
  EXPECT_GT(m.steps, 0) << "seed " << seed;
}

// The float surface interpolated multilinearly between the table's knots, exactly (in double), at
// the input codes: the value the integer arithmetic approximates.
inline double interpolated(const ResolvedModel& model, const std::vector<double>& knot_values, const std::int16_t* codes) {
  const size_t n = model.axes.size();
  std::vector<size_t> cell(n);
  std::vector<double> t(n);
  for (size_t a = 0; a < n; ++a) {
    const FixedAxis& axis = model.axes[a];
    const std::int32_t x = std::clamp<std::int32_t>(codes[a], axis.min_code, axis.max_code);
    size_t c = 0;
    while (c + 2 < axis.knots.size() && axis.knots[c + 1] <= x) ++c;
    cell[a] = c;
    t[a] = static_cast<double>(x - axis.knots[c]) / static_cast<double>(axis.knots[c + 1] - axis.knots[c]);
  }
  double value = 0.0;
  for (int corner = 0; corner < (1 << n); ++corner) {
    double weight = 1.0;
    size_t index = 0;
    for (size_t a = 0; a < n; ++a) {
      const bool upper = (corner >> a) & 1;
      weight *= upper ? t[a] : 1.0 - t[a];
      index += (cell[a] + (upper ? 1 : 0)) * static_cast<size_t>(model.axes[a].stride);
    }
    if (weight != 0.0) value += weight * knot_values[index];
  }
  return value;
}

// Codes to try on one axis: the int16 limits, the range's codes and their neighbours, every knot
// and its neighbours, and random codes.
inline std::vector<std::int16_t> code_probes(const FixedAxis& axis, Random& r) {
  std::set<std::int32_t> codes = {-32768, 32767, axis.min_code, axis.max_code, axis.min_code - 1, axis.max_code + 1};
  for (std::int32_t knot : axis.knots)
    for (std::int32_t d : {-1, 0, 1}) codes.insert(knot + d);
  for (int k = 0; k < 8; ++k) codes.insert(r.integer(axis.min_code, axis.max_code));
  std::vector<std::int16_t> out;
  for (std::int32_t c : codes)
    if (c >= -32768 && c <= 32767) out.push_back(static_cast<std::int16_t>(c));
  return out;
}

inline void check_fixed_point(std::uint64_t seed, const Spec& spec, const std::string& yaml, Tally& tally) {
  if (spec.inputs.size() > 3) return;
  ResolvedModel model;
  try {
    model = resolve_fixed_point(spec, "property");
  } catch (const SpecError& e) {
    ++tally.fixed_refused;  // `generate` refuses it with a message (tolerance, table size, format)
    if (std::getenv("FLCGEN_PROPERTY_VERBOSE")) std::fprintf(stderr, "seed %llu: %s\n", static_cast<unsigned long long>(seed), e.what());
    return;
  }
  ++tally.fixed_accepted;
  const FixedController fixed(model);
  const Engine quantized(model.quantized_spec);
  const double lsb = q_resolution(model.output_format);
  // The float surface at every table entry's knots, as fill_table computed it.
  std::vector<double> knot_values(model.table.size());
  std::vector<double> x(model.axes.size());
  for (size_t index = 0; index < knot_values.size(); ++index) {
    for (size_t a = 0; a < model.axes.size(); ++a) {
      const FixedAxis& axis = model.axes[a];
      x[a] = from_code(axis.knots[(index / static_cast<size_t>(axis.stride)) % axis.knots.size()], axis.format);
    }
    knot_values[index] = quantized.evaluate(x.data());
  }
  // The resolver's own test for an exact table (resolved_model.cpp).
  bool exact = model.grid == GridKind::kKnots && spec.blocks.front().conjunction == TNorm::kProduct &&
               spec.outputs.front().is_constant_sugeno() && model.grid_reason.rfind("auto: product AND", 0) == 0;
  if (exact) ++tally.fixed_exact;

  Random r(seed ^ 0xf1eedu);
  std::vector<std::vector<std::int16_t>> axis_codes;
  for (const FixedAxis& axis : model.axes) axis_codes.push_back(code_probes(axis, r));
  const size_t n = model.axes.size();
  std::int16_t codes[3] = {};
  double decoded[3] = {};
  int failures = 0;
  const auto check = [&] {
    ++tally.fixed_vectors;
    const std::int16_t y = fixed.omega(codes);
    std::string at;
    for (size_t a = 0; a < n; ++a) at += (a ? ", " : "") + std::to_string(codes[a]);
    if ((y < model.output_min_code || y > model.output_max_code) && ++failures <= 3)
      ADD_FAILURE() << "seed " << seed << ": omega code " << y << " at (" << at << ") outside the output codes ["
                    << model.output_min_code << ", " << model.output_max_code << "]\n"
                    << yaml;
    const double value = from_code(y, model.output_format);
    const double interpolation_error = std::abs(value - interpolated(model, knot_values, codes)) / lsb;
    tally.worst_interpolation_error_over_bound =
        std::max(tally.worst_interpolation_error_over_bound, interpolation_error / model.error_bound_lsb);
    if (interpolation_error > model.error_bound_lsb * (1 + 1e-9) && ++failures <= 3)
      ADD_FAILURE() << "seed " << seed << ": at codes (" << at << ") the fixed output is " << interpolation_error
                    << " LSB from the interpolated float surface, beyond error_bound_lsb " << model.error_bound_lsb
                    << "\n"
                    << yaml;
    if (exact) {
      for (size_t a = 0; a < n; ++a) decoded[a] = from_code(codes[a], model.axes[a].format);
      const double float_error = std::abs(value - quantized.evaluate(decoded)) / lsb;
      tally.worst_exact_error_over_bound = std::max(tally.worst_exact_error_over_bound, float_error / model.error_bound_lsb);
      if (float_error > model.error_bound_lsb * (1 + 1e-9) && ++failures <= 3)
        ADD_FAILURE() << "seed " << seed << ": the knots table is called exact (" << model.grid_reason
                      << "), but at codes (" << at << ") the fixed output is " << float_error
                      << " LSB from the float engine, beyond error_bound_lsb " << model.error_bound_lsb << "\n"
                      << yaml;
    }
  };
  if (n == 1) {
    for (std::int16_t c : axis_codes[0]) {
      codes[0] = c;
      check();
    }
    return;
  }
  for (int k = 0; k < 400; ++k) {
    for (size_t a = 0; a < n; ++a)
      codes[a] = axis_codes[a][static_cast<size_t>(r.integer(0, static_cast<int>(axis_codes[a].size()) - 1))];
    check();
  }
}

}  // namespace flcgen::property
