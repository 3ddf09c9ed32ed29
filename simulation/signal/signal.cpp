#include "signal/signal.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flcgen::sim {
namespace {

constexpr double kTwoPi = 6.283185307179586;

Signal::Component component(Signal::Kind kind) {
  Signal::Component c;
  c.kind = kind;
  return c;
}

double deterministic_value(const Signal::Component& c, double t, size_t& cursor) {
  switch (c.kind) {
    case Signal::Kind::kConstant:
    case Signal::Kind::kNoise: return c.value;
    case Signal::Kind::kStep: return t + kSignalTimeToleranceS >= c.at_s ? c.final_value : c.value;
    case Signal::Kind::kRamp: return t <= c.at_s ? c.value : c.value + c.slope_per_s * (t - c.at_s);
    case Signal::Kind::kSine: return c.value + c.amplitude * std::sin(kTwoPi * c.frequency_hz * t + c.phase_rad);
    case Signal::Kind::kPiecewiseLinear: return interpolate(c.points, t, cursor);
  }
  return 0.0;
}

}  // namespace

double interpolate(const std::vector<SignalPoint>& points, double t, size_t& cursor) {
  const size_t n = points.size();
  if (t + kSignalTimeToleranceS >= points.back().t_s) return points.back().value;
  if (t < points.front().t_s) return points.front().value;
  // Invariant sought: points[cursor].t <= t (within tolerance) < points[cursor + 1].t.
  if (cursor + 1 >= n || points[cursor].t_s > t + kSignalTimeToleranceS) {
    const auto after = std::upper_bound(points.begin(), points.end(), t + kSignalTimeToleranceS,
                                        [](double time, const SignalPoint& p) { return time < p.t_s; });
    cursor = static_cast<size_t>(after - points.begin()) - 1;
  }
  while (cursor + 1 < n && points[cursor + 1].t_s <= t + kSignalTimeToleranceS) ++cursor;
  const SignalPoint& a = points[cursor];
  const SignalPoint& b = points[cursor + 1];
  const double fraction = std::clamp((t - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0);
  return a.value + fraction * (b.value - a.value);
}

Signal Signal::constant(double value) {
  Signal s;
  Component c = component(Kind::kConstant);
  c.value = value;
  s.components_.push_back(c);
  return s;
}

Signal Signal::step(double at_s, double before, double after) {
  Signal s;
  Component c = component(Kind::kStep);
  c.at_s = at_s;
  c.value = before;
  c.final_value = after;
  s.components_.push_back(c);
  return s;
}

Signal Signal::ramp(double start_s, double slope_per_s, double before) {
  Signal s;
  Component c = component(Kind::kRamp);
  c.at_s = start_s;
  c.slope_per_s = slope_per_s;
  c.value = before;
  s.components_.push_back(c);
  return s;
}

Signal Signal::sine(double amplitude, double frequency_hz, double phase_rad, double offset) {
  Signal s;
  Component c = component(Kind::kSine);
  c.amplitude = amplitude;
  c.frequency_hz = frequency_hz;
  c.phase_rad = phase_rad;
  c.value = offset;
  s.components_.push_back(c);
  return s;
}

Signal Signal::piecewise_linear(std::vector<SignalPoint> points) {
  if (points.empty()) throw std::invalid_argument("a piecewise-linear signal needs at least one point");
  for (size_t i = 1; i < points.size(); ++i)
    if (points[i].t_s < points[i - 1].t_s)
      throw std::invalid_argument("the times of a piecewise-linear signal must not decrease (point " +
                                  std::to_string(i) + ")");
  Signal s;
  Component c = component(Kind::kPiecewiseLinear);
  c.points = std::move(points);
  s.components_.push_back(std::move(c));
  return s;
}

Signal Signal::noise(double sigma, double mean) {
  Signal s;
  Component c = component(Kind::kNoise);
  c.sigma = sigma;
  c.value = mean;
  s.components_.push_back(c);
  return s;
}

Signal Signal::operator+(const Signal& other) const {
  Signal sum = *this;
  sum.components_.insert(sum.components_.end(), other.components_.begin(), other.components_.end());
  return sum;
}

bool Signal::is_random() const {
  return std::any_of(components_.begin(), components_.end(),
                     [](const Component& c) { return c.kind == Kind::kNoise && c.sigma != 0.0; });
}

double Signal::mean_at(double t) const {
  double sum = 0.0;
  for (const Component& c : components_) {
    size_t cursor = 0;
    sum += deterministic_value(c, t, cursor);
  }
  return sum;
}

Signal::Sampler::Sampler(const Signal& signal, std::uint64_t noise_seed)
    : signal_(&signal), cursors_(signal.components_.size(), 0), noise_(noise_seed) {}

double Signal::Sampler::operator()(double t) {
  double sum = 0.0;
  const std::vector<Component>& components = signal_->components_;
  for (size_t i = 0; i < components.size(); ++i) {
    const Component& c = components[i];
    sum += deterministic_value(c, t, cursors_[i]);
    if (c.kind == Kind::kNoise) sum += noise_(c.sigma);
  }
  return sum;
}

}  // namespace flcgen::sim
