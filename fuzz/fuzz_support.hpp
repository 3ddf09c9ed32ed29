// What every fuzz target shares: the input as text, the one way to report a finding, and a
// bit-for-bit comparison of two specs for the round-trip targets.
//
// A reader's documented answer to bad input is a SpecError (file:line:col, exit 2); the targets
// catch that and nothing else, so any other exception escapes to libFuzzer and counts as a crash,
// as do sanitizer reports (the tree is built with -fno-sanitize-recover=all).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzzy/engine.hpp"
#include "spec/spec.hpp"

namespace flcgen::fuzz {

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

// Runs the float engine on a spec the loader accepted, the way `eval` does: at both range limits,
// the middle, and beyond both limits of every input (3^n points for up to 3 inputs, one line per
// input beyond). A sanitizer report on the way is a finding; the values are not judged here (the
// property tests in tests/property do that on generated specs).
inline void evaluate_everywhere(const Spec& spec) {
  const Engine engine(spec);
  const std::size_t n = spec.inputs.size();
  std::vector<double> x(n);
  const auto probe = [&](std::size_t i, int which) {
    const InputVariable& input = spec.inputs[i];
    switch (which) {
      case 0: return input.min;
      case 1: return input.max;
      case 2: return input.min + 0.5 * (input.max - input.min);
      case 3: return input.min - 1.0;
      default: return input.max + 1.0;
    }
  };
  std::vector<int> pick(n, 0);
  const int choices = n <= 3 ? 5 : 3;
  for (;;) {
    for (std::size_t i = 0; i < n; ++i) x[i] = probe(i, pick[i]);
    volatile double y = engine.evaluate(x.data());
    (void)y;
    std::size_t i = n;
    while (i > 0 && ++pick[i - 1] == choices) pick[--i] = 0;
    if (i == 0) break;
  }
}

inline bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// The first difference between two specs in the fields the interop formats carry (those that
// tests/interop's expect_same_spec compares), numbers bit for bit; empty when there is none.
inline std::string spec_difference(const Spec& a, const Spec& b) {
  const auto number = [](double v) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", v);
    return std::string(text);
  };
  const auto numbers = [&](const std::string& what, double p, double q) {
    return same_bits(p, q) ? std::string() : what + ": " + number(p) + " vs " + number(q);
  };
  const auto terms = [&](const std::string& what, const Term& p, const Term& q) -> std::string {
    if (p.name != q.name) return what + " name: " + p.name + " vs " + q.name;
    if (p.shape != q.shape) return what + " " + p.name + " shape: " + shape_name(p.shape) + " vs " + shape_name(q.shape);
    for (int k = 0; k < p.point_count(); ++k)
      if (std::string d = numbers(what + " " + p.name + " point " + std::to_string(k), p.points[k], q.points[k]); !d.empty())
        return d;
    return "";
  };
  if (a.name != b.name) return "name: " + a.name + " vs " + b.name;
  if (a.inputs.size() != b.inputs.size()) return "input count";
  for (std::size_t i = 0; i < a.inputs.size(); ++i) {
    const InputVariable &x = a.inputs[i], &y = b.inputs[i];
    if (x.name != y.name) return "input name: " + x.name + " vs " + y.name;
    if (x.role != y.role) return "input " + x.name + " role";
    if (std::string d = numbers("input " + x.name + " min", x.min, y.min); !d.empty()) return d;
    if (std::string d = numbers("input " + x.name + " max", x.max, y.max); !d.empty()) return d;
    if (x.terms.size() != y.terms.size()) return "input " + x.name + " term count";
    for (std::size_t t = 0; t < x.terms.size(); ++t)
      if (std::string d = terms("input " + x.name + " term", x.terms[t], y.terms[t]); !d.empty()) return d;
  }
  const OutputVariable &p = a.output, &q = b.output;
  if (p.name != q.name) return "output name: " + p.name + " vs " + q.name;
  if (p.kind != q.kind) return std::string("output kind: ") + output_kind_name(p.kind) + " vs " + output_kind_name(q.kind);
  if (std::string d = numbers("output min", p.min, q.min); !d.empty()) return d;
  if (std::string d = numbers("output max", p.max, q.max); !d.empty()) return d;
  if (std::string d = numbers("output default", p.default_value, q.default_value); !d.empty()) return d;
  if (p.terms.size() != q.terms.size()) return "output term count";
  for (std::size_t t = 0; t < p.terms.size(); ++t) {
    const OutputTerm &u = p.terms[t], &v = q.terms[t];
    if (u.name != v.name) return "output term name: " + u.name + " vs " + v.name;
    if (p.kind != OutputKind::kMamdani)
      if (std::string d = numbers("output term " + u.name, u.value, v.value); !d.empty()) return d;
    if (p.kind == OutputKind::kLinear) {
      if (u.coefficients.size() != v.coefficients.size()) return "output term " + u.name + " coefficient count";
      for (std::size_t c = 0; c < u.coefficients.size(); ++c)
        if (std::string d = numbers("output term " + u.name + " coefficient " + std::to_string(c), u.coefficients[c],
                                    v.coefficients[c]);
            !d.empty())
          return d;
    }
    if (p.kind == OutputKind::kMamdani)
      if (std::string d = terms("output set", u.set, v.set); !d.empty()) return d;
  }
  const Inference &m = a.inference, &n = b.inference;
  if (m.and_operator != n.and_operator) return "and operator";
  if (m.or_operator != n.or_operator) return "or operator";
  if (m.defuzzifier != n.defuzzifier) return "defuzzifier";
  if (a.is_mamdani()) {
    if (m.implication != n.implication) return "implication";
    if (m.aggregation != n.aggregation) return "aggregation";
    if (m.resolution != n.resolution) return "resolution";
    if (m.sampling != n.sampling) return "sampling";
  }
  if (a.rules.size() != b.rules.size()) return "rule count";
  for (std::size_t r = 0; r < a.rules.size(); ++r) {
    if (a.rules[r].antecedent != b.rules[r].antecedent) return "rule " + std::to_string(r) + " antecedent";
    if (a.rules[r].consequent != b.rules[r].consequent) return "rule " + std::to_string(r) + " consequent";
    if (a.rules[r].connective != b.rules[r].connective) return "rule " + std::to_string(r) + " connective";
  }
  return "";
}

}  // namespace flcgen::fuzz
