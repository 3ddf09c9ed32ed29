#include "optimizer/parameter_coding.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "common/number_format.hpp"
#include "fixed_point/resolved_model.hpp"

namespace flcgen {
namespace {

// Rounds to a multiple of the resolution: exactly, for a power of two (an LSB); for 1e-6, dividing
// by the exact 1e6 gives the double nearest k / 10^6, which prints as k / 10^6.
double round_to_resolution(double v, double resolution = kTunedValueResolution) {
  int exponent = 0;
  if (std::frexp(resolution, &exponent) == 0.5) return std::ldexp(std::round(std::ldexp(v, 1 - exponent)), exponent - 1);
  return std::round(v * (1.0 / resolution)) / (1.0 / resolution);
}

std::vector<double> distinct_sorted(const std::vector<double>& values) {
  std::set<double> unique(values.begin(), values.end());
  return {unique.begin(), unique.end()};
}

}  // namespace

ParameterCoding::OrderedSet ParameterCoding::make_set(std::vector<double> values, bool symmetric, double center,
                                                      double min_gap, double resolution, const std::string& name,
                                                      const SourceLocation& where) {
  OrderedSet set;
  set.grid_resolution = resolution;
  set.values = distinct_sorted(values);
  set.symmetric = symmetric;
  set.center = center;
  set.first_parameter = parameters_.size();
  const std::vector<double>& v = set.values;

  std::vector<double> run;  // the coded run: its first and last values stay fixed
  if (symmetric) {
    const double tolerance = 1e-9 * (v.back() - v.front());
    for (size_t k = 0; k < v.size(); ++k)
      if (std::abs((v[k] - center) + (v[v.size() - 1 - k] - center)) > tolerance)
        throw SpecError(where, name + ": breakpoints are not symmetric about " + format_number(center) + " (" +
                                   format_number(v[k]) + " has no mirror image); drop 'symmetric' or fix the spec");
    run.push_back(center);
    for (double value : v)
      if (value > center + tolerance) run.push_back(value);
  } else {
    run = v;
  }
  set.start = run.front();
  set.end = run.back();
  const size_t gaps = run.size() - 1;
  for (size_t k = 0; k < gaps; ++k)
    // With an even count the first gap of the upper half is half of the middle gap.
    set.gap_minimum.push_back(symmetric && v.size() % 2 == 0 && k == 0 ? 0.5 * min_gap : min_gap);
  if (gaps < 2) return set;  // nothing between the fixed ends

  double minimum_total = 0.0;
  for (double m : set.gap_minimum) minimum_total += m;
  const double span = set.end - set.start;
  if (!(span - minimum_total > 0.0))
    throw SpecError(where, name + ": tuning.min_gap " + format_number(base_.tuning->min_gap) + " of the range (" +
                               format_number(min_gap) + ") leaves no room for " + std::to_string(gaps) +
                               " gaps in a span of " + format_number(span) + "; lower min_gap");
  const auto slack_of = [&](size_t k) { return std::max(run[k + 1] - run[k] - set.gap_minimum[k], 1e-9 * span); };
  const double bound = std::log(gap_ratio_);
  for (size_t k = 1; k < gaps; ++k) {
    const double theta = std::log(slack_of(k) / slack_of(0));
    parameters_.push_back({name + ".gap[" + std::to_string(k) + "]", std::min(-bound, theta), std::max(bound, theta),
                           theta});
  }
  set.parameter_count = parameters_.size() - set.first_parameter;
  return set;
}

std::vector<double> ParameterCoding::OrderedSet::decode(const double* theta, Rounding rounding) const {
  if (parameter_count == 0) return values;
  const size_t gaps = gap_minimum.size();
  std::vector<double> weights(gaps, 1.0);
  double total = 1.0, minimum_total = gap_minimum[0];
  for (size_t k = 1; k < gaps; ++k) {
    weights[k] = std::exp(theta[k - 1]);
    total += weights[k];
    minimum_total += gap_minimum[k];
  }
  const double slack = (end - start) - minimum_total;
  std::vector<double> run = {start};
  double at = start;
  for (size_t k = 0; k + 1 < gaps; ++k) {
    at += gap_minimum[k] + slack * weights[k] / total;
    run.push_back(round_to_resolution(at, resolution(rounding)));
  }
  run.push_back(end);
  if (!symmetric) return run;
  // Mirror the upper half; the center is a value of its own only when the count is odd.
  std::vector<double> out = {values.front()};
  for (size_t k = run.size() - 1; k-- > 1;) out.push_back(2.0 * center - run[k]);
  if (values.size() % 2 == 1) out.push_back(center);
  out.insert(out.end(), run.begin() + 1, run.end());
  return out;
}

ParameterCoding::ParameterCoding(const Spec& spec) : base_(spec) {
  if (!spec.tuning) throw SpecError({spec.source_path, 1, 1}, "the spec has no 'tuning' section: nothing is free to tune");
  const TuningSection& tuning = *spec.tuning;
  gap_ratio_ = tuning.gap_ratio;

  for (const FreeBreakpoints& free : tuning.breakpoints) {
    size_t index = 0;
    while (spec.inputs[index].name != free.input) ++index;
    const InputVariable& input = spec.inputs[index];
    std::vector<double> points;
    for (const Term& term : input.terms) points.insert(points.end(), term.points.begin(), term.points.begin() + term.point_count());
    const double width = input.max - input.min;
    inputs_.push_back({index, make_set(points, free.symmetric, 0.5 * (input.min + input.max), tuning.min_gap * width,
                                       q_resolution(input_format_of(spec, index)), input.name, free.where)});
  }
  if (tuning.output) {
    output_free_ = true;
    std::vector<double> constants;
    for (const OutputTerm& term : spec.outputs[0].terms) constants.push_back(term.value);
    const double width = spec.outputs[0].max - spec.outputs[0].min;
    output_set_ = make_set(constants, tuning.output->symmetric, 0.5 * (spec.outputs[0].min + spec.outputs[0].max),
                           tuning.min_gap * width, q_resolution(output_format_of(spec)), spec.outputs[0].name, tuning.where);
    if (tuning.output->min_scale < tuning.output->max_scale || tuning.output->max_scale < 1.0) {
      output_scale_parameter_ = static_cast<int>(parameters_.size());
      parameters_.push_back({spec.outputs[0].name + ".scale", tuning.output->min_scale, tuning.output->max_scale,
                             std::clamp(1.0, tuning.output->min_scale, tuning.output->max_scale)});
    }
  }
  for (const auto& [key, bounds] : tuning.guidance)
    for (const GuidanceField& field : kGuidanceFields)
      if (key == field.key) {
        guidance_parameters_.push_back({field.member, parameters_.size()});
        parameters_.push_back({key, bounds.min, bounds.max, std::clamp(spec.guidance.*field.member, bounds.min, bounds.max)});
      }
  if (parameters_.empty()) throw SpecError(tuning.where, "tuning: no free parameter (every listed set has fixed ends only)");
}

std::vector<double> ParameterCoding::initial() const {
  std::vector<double> x;
  for (const ParameterInfo& p : parameters_) x.push_back(p.initial);
  return x;
}
std::vector<double> ParameterCoding::lower_bounds() const {
  std::vector<double> x;
  for (const ParameterInfo& p : parameters_) x.push_back(p.lower);
  return x;
}
std::vector<double> ParameterCoding::upper_bounds() const {
  std::vector<double> x;
  for (const ParameterInfo& p : parameters_) x.push_back(p.upper);
  return x;
}

Spec ParameterCoding::decode(const std::vector<double>& raw, Rounding rounding) const {
  std::vector<double> x(parameters_.size());
  for (size_t k = 0; k < x.size(); ++k) x[k] = std::clamp(raw[k], parameters_[k].lower, parameters_[k].upper);
  Spec spec = base_;
  for (const InputCoding& coding : inputs_) {
    const std::vector<double> moved = coding.set.decode(x.data() + coding.set.first_parameter, rounding);
    for (Term& term : spec.inputs[coding.input].terms)
      for (int k = 0; k < term.point_count(); ++k) {
        const size_t rank = static_cast<size_t>(
            std::lower_bound(coding.set.values.begin(), coding.set.values.end(), term.points[k]) - coding.set.values.begin());
        term.points[k] = moved[rank];
      }
  }
  if (output_free_) {
    const std::vector<double> moved = output_set_.decode(x.data() + output_set_.first_parameter, rounding);
    const double scale = output_scale_parameter_ >= 0 ? x[static_cast<size_t>(output_scale_parameter_)] : 1.0;
    for (OutputTerm& term : spec.outputs[0].terms) {
      const size_t rank = static_cast<size_t>(
          std::lower_bound(output_set_.values.begin(), output_set_.values.end(), term.value) - output_set_.values.begin());
      term.value = scale == 1.0 ? moved[rank]
                                : round_to_resolution(output_set_.center + scale * (moved[rank] - output_set_.center),
                                                      output_set_.resolution(rounding));
    }
  }
  for (const auto& [member, parameter] : guidance_parameters_) spec.guidance.*member = round_to_resolution(x[parameter]);
  return spec;
}

}  // namespace flcgen
