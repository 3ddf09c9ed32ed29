#include "plant/transfer_function.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace flcgen::sim {
namespace {

std::vector<double> without_leading_zeros(const std::vector<double>& coefficients, const char* name) {
  for (double c : coefficients)
    if (!std::isfinite(c)) throw std::invalid_argument(std::string(name) + " has a coefficient that is not finite");
  size_t first = 0;
  while (first < coefficients.size() && coefficients[first] == 0.0) ++first;
  return {coefficients.begin() + static_cast<long>(first), coefficients.end()};
}

}  // namespace

ContinuousStateSpace to_state_space(const TransferFunction& tf) {
  std::vector<double> num = without_leading_zeros(tf.numerator, "the numerator");
  const std::vector<double> den = without_leading_zeros(tf.denominator, "the denominator");
  if (den.empty()) throw std::invalid_argument("the denominator is zero");
  if (num.empty()) num = {0.0};
  const int n = static_cast<int>(den.size()) - 1, m = static_cast<int>(num.size()) - 1;
  if (m > n)
    throw std::invalid_argument("the transfer function is improper: the numerator has degree " + std::to_string(m) +
                                ", the denominator " + std::to_string(n) +
                                "; expected a numerator of degree at most the denominator's");
  if (n > kMaxStates)
    throw std::invalid_argument("the denominator has degree " + std::to_string(n) + "; at most " +
                                std::to_string(kMaxStates) + " is supported");
  const double lead = den.front();
  // a[i] and b[i] are the coefficients of s^i after dividing by den's leading coefficient.
  std::vector<double> a(static_cast<size_t>(n) + 1), b(static_cast<size_t>(n) + 1, 0.0);
  for (int i = 0; i <= n; ++i) a[static_cast<size_t>(i)] = den[static_cast<size_t>(n - i)] / lead;
  for (int i = 0; i <= m; ++i) b[static_cast<size_t>(i)] = num[static_cast<size_t>(m - i)] / lead;
  const double feedthrough = b[static_cast<size_t>(n)];

  ContinuousStateSpace ss;
  ss.A = Eigen::MatrixXd::Zero(n, n);
  ss.B = Eigen::MatrixXd::Zero(n, 1);
  ss.C = Eigen::MatrixXd::Zero(1, n);
  ss.D = Eigen::MatrixXd::Constant(1, 1, feedthrough);
  for (int i = 0; i + 1 < n; ++i) ss.A(i, i + 1) = 1.0;
  for (int i = 0; i < n; ++i) {
    ss.A(n - 1, i) = -a[static_cast<size_t>(i)];
    ss.C(0, i) = b[static_cast<size_t>(i)] - feedthrough * a[static_cast<size_t>(i)];
  }
  if (n > 0) ss.B(n - 1, 0) = 1.0;
  return ss;
}

}  // namespace flcgen::sim
