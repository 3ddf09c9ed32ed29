// Single-input single-output transfer functions G(s) = num(s) / den(s), as state space.
//
// Coefficients are listed from the highest power of s down (MATLAB's order): num [2, 1] and
// den [0.5, 1] is (2 s + 1) / (0.5 s + 1). The model must be proper (degree of num <= degree of
// den): an improper one would differentiate its input, which no sampled plant can. Strictly
// proper models have D = 0; equal degrees give the direct feedthrough D = b_n / a_n.
#pragma once

#include <vector>

#include "plant/state_space.hpp"

namespace flcgen::sim {

struct TransferFunction {
  std::vector<double> numerator, denominator;
};

// Controllable canonical form of G: with den normalised to s^n + a_{n-1} s^{n-1} + ... + a_0
// and num to b_n s^n + ... + b_0,
//
//   x_i' = x_{i+1} (i < n),   x_n' = -a_0 x_1 - ... - a_{n-1} x_n + u,
//   y = (b_0 - b_n a_0) x_1 + ... + (b_{n-1} - b_n a_{n-1}) x_n + b_n u.
//
// Leading zero coefficients are dropped first. Throws std::invalid_argument for an improper
// model, a zero denominator, a non-finite coefficient or an order beyond kMaxStates.
ContinuousStateSpace to_state_space(const TransferFunction& tf);

}  // namespace flcgen::sim
