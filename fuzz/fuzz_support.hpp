// What every fuzz target shares: the input as text, the one way to report a finding, and a
// comparison of two specs, through their YAML, for the round-trip targets.
//
// A reader's documented answer to bad input is a SpecError (file:line:col, exit 2); the targets
// catch that and nothing else, so any other exception escapes to libFuzzer and counts as a crash,
// as do sanitizer reports (the tree is built with -fno-sanitize-recover=all).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "fuzzy/engine.hpp"
#include "interop/interop.hpp"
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

// The first difference between two specs in what the interop formats carry, as the spec's own
// YAML writes them (every field of the model, numbers with all their digits), comments left out;
// empty when there is none.
inline std::string spec_difference(const Spec& a, const Spec& b) {
  const auto lines = [](const Spec& spec) {
    std::vector<std::string> kept;
    std::istringstream in(interop::spec_to_yaml(spec));
    for (std::string line; std::getline(in, line);)
      if (line.rfind("#", 0) != 0) kept.push_back(line);
    return kept;
  };
  const std::vector<std::string> p = lines(a), q = lines(b);
  for (std::size_t k = 0; k < std::min(p.size(), q.size()); ++k)
    if (p[k] != q[k]) return "line " + std::to_string(k + 1) + ": '" + p[k] + "' vs '" + q[k] + "'";
  if (p.size() != q.size()) return "line count " + std::to_string(p.size()) + " vs " + std::to_string(q.size());
  return "";
}

}  // namespace flcgen::fuzz
