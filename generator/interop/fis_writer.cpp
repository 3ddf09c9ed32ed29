// Writes a Spec as a MATLAB .fis file (the layout MATLAB's writefis uses), read by MATLAB, Octave's
// fuzzy-logic toolkit and fuzzylite's FisImporter.
#include <algorithm>
#include <array>
#include <sstream>

#include "interop/interop_detail.hpp"

namespace flcgen::interop::detail {
namespace {

// MATLAB's parameters of a term, in MATLAB's order: "'trimf',[0 0.5 1]".
//
// The breakpoint shapes are written as trimf / trapmf, a shoulder as the trapezoid it is on the
// range: left_shoulder (a, b) as [s s a b], s = min(range min, a); right_shoulder (a, b) as
// [a b e e], e = max(range max, b). Octave's fuzzy-logic toolkit refuses a vertical edge (it
// requires a < b < c of a trimf, a < b and c < d of a trapmf), so a vertical edge at or beyond the
// range limit has its foot moved outwards by the range's width: on the range, where flcgen clamps
// its inputs, the function is the same, the point on the edge included. An interior vertical edge
// is written as it is.
std::string mf_text(const Term& term, double lo, double hi) {
  const auto& p = term.points;
  std::vector<double> params;
  const char* mf = "";
  if (term.piecewise_linear()) {
    std::array<double, 4> t{};  // as a trapezoid a <= b <= c <= d
    switch (term.shape) {
      case Shape::kTriangle: t = {p[0], p[1], p[1], p[2]}; break;
      case Shape::kTrapezoid: t = {p[0], p[1], p[2], p[3]}; break;
      case Shape::kLeftShoulder: t = {std::min(lo, p[0]), std::min(lo, p[0]), p[0], p[1]}; break;
      default: t = {p[0], p[1], std::max(hi, p[1]), std::max(hi, p[1])}; break;
    }
    const bool left_foot = t[0] == t[1] && t[0] <= lo, right_foot = t[2] == t[3] && t[3] >= hi;
    if (left_foot) t[0] -= hi - lo;
    if (right_foot) t[3] += hi - lo;
    if (term.shape == Shape::kTriangle && !left_foot && !right_foot) {
      mf = "trimf";
      params = {p[0], p[1], p[2]};
    } else {
      mf = "trapmf";
      params = {t[0], t[1], t[2], t[3]};
    }
  }
  switch (term.shape) {
    case Shape::kTriangle:
    case Shape::kTrapezoid:
    case Shape::kLeftShoulder:
    case Shape::kRightShoulder: break;
    case Shape::kGaussian: mf = "gaussmf"; params = {p[1], p[0]}; break;
    case Shape::kGaussian2: mf = "gauss2mf"; params = {p[1], p[0], p[3], p[2]}; break;
    case Shape::kBell: mf = "gbellmf"; params = {p[1], p[2], p[0]}; break;
    case Shape::kSigmoid: mf = "sigmf"; params = {p[1], p[0]}; break;
    case Shape::kSigmoidDifference: mf = "dsigmf"; params = {p[1], p[0], p[2], p[3]}; break;
    case Shape::kSigmoidProduct: mf = "psigmf"; params = {p[1], p[0], p[2], p[3]}; break;
    case Shape::kZShape: mf = "zmf"; params = {p[0], p[1]}; break;
    case Shape::kSShape: mf = "smf"; params = {p[0], p[1]}; break;
    case Shape::kPiShape: mf = "pimf"; params = {p[0], p[1], p[2], p[3]}; break;
  }
  std::string out = std::string("'") + mf + "',[";
  for (size_t k = 0; k < params.size(); ++k) out += (k ? " " : "") + number_text(params[k]);
  return out + "]";
}

std::string range_text(double lo, double hi) { return "[" + number_text(lo) + " " + number_text(hi) + "]"; }

const char* defuzz_method(Defuzzifier d) {
  switch (d) {
    case Defuzzifier::kWeightedAverage: return "wtaver";
    case Defuzzifier::kWeightedSum: return "wtsum";
    case Defuzzifier::kCentroid: return "centroid";
    case Defuzzifier::kBisector: return "bisector";
    case Defuzzifier::kMeanOfMaximum: return "mom";
    case Defuzzifier::kSmallestOfMaximum: return "som";
    case Defuzzifier::kLargestOfMaximum: return "lom";
  }
  return "?";
}

}  // namespace

std::string write_fis(const Spec& spec) {
  const bool mamdani = spec.is_mamdani();
  const OutputVariable& output = spec.output;
  const double middle = 0.5 * (output.min + output.max);
  if (output.default_value != middle)
    export_error(output.where, "output '" + output.name + "': default " + number_text(output.default_value) +
                                   " cannot be written to a .fis file, whose evaluators answer the middle of the "
                                   "range when no rule fires; expected default " + number_text(middle));
  if (mamdani && (spec.inference.resolution != 101 || spec.inference.sampling != Inference::Sampling::kEndpoints))
    export_error(output.where, "output '" + output.name + "': MATLAB and Octave sample a Mamdani output at 101 points, "
                               "both ends included, and the spec samples " + std::to_string(spec.inference.resolution) +
                               (spec.inference.sampling == Inference::Sampling::kEndpoints ? " points (endpoints)"
                                                                                           : " midpoints") +
                               "; expected inference resolution: 101 and sampling: endpoints");

  std::ostringstream out;
  out << "[System]\n"
      << "Name='" << spec.name << "'\n"
      << "Type='" << (mamdani ? "mamdani" : "sugeno") << "'\n"
      << "Version=2.0\n"
      << "NumInputs=" << spec.inputs.size() << "\n"
      << "NumOutputs=1\n"
      << "NumRules=" << spec.rules.size() << "\n"
      << "AndMethod='" << (spec.inference.and_operator == AndOperator::kMin ? "min" : "prod") << "'\n"
      << "OrMethod='" << (spec.inference.or_operator == OrOperator::kMax ? "max" : "probor") << "'\n";
  if (mamdani)
    out << "ImpMethod='" << (spec.inference.implication == Implication::kMin ? "min" : "prod") << "'\n"
        << "AggMethod='" << (spec.inference.aggregation == Aggregation::kMax ? "max" : "sum") << "'\n";
  else  // every Sugeno rule counts on its own: sum, as flcgen's weighted average
    out << "ImpMethod='prod'\nAggMethod='sum'\n";
  out << "DefuzzMethod='" << defuzz_method(spec.inference.defuzzifier) << "'\n";

  for (size_t i = 0; i < spec.inputs.size(); ++i) {
    const InputVariable& input = spec.inputs[i];
    out << "\n[Input" << i + 1 << "]\n"
        << "Name='" << input.name << "'\n"
        << "Range=" << range_text(input.min, input.max) << "\n"
        << "NumMFs=" << input.terms.size() << "\n";
    for (size_t t = 0; t < input.terms.size(); ++t)
      out << "MF" << t + 1 << "='" << input.terms[t].name << "':" << mf_text(input.terms[t], input.min, input.max) << "\n";
  }
  out << "\n[Output1]\n"
      << "Name='" << output.name << "'\n"
      << "Range=" << range_text(output.min, output.max) << "\n"
      << "NumMFs=" << output.terms.size() << "\n";
  for (size_t t = 0; t < output.terms.size(); ++t) {
    const OutputTerm& term = output.terms[t];
    out << "MF" << t + 1 << "='" << term.name << "':";
    switch (output.kind) {
      case OutputKind::kMamdani: out << mf_text(term.set, output.min, output.max); break;
      case OutputKind::kConstant: out << "'constant',[" << number_text(term.value) << "]"; break;
      case OutputKind::kLinear:
        out << "'linear',[";
        for (double c : term.coefficients) out << number_text(c) << " ";
        out << number_text(term.value) << "]";
        break;
    }
    out << "\n";
  }

  out << "\n[Rules]\n";
  for (const Rule& rule : spec.rules) {
    for (size_t i = 0; i < rule.antecedent.size(); ++i)
      out << (i ? " " : "") << (rule.antecedent[i] == Rule::kAnyTerm ? 0 : rule.antecedent[i] + 1);
    out << ", " << rule.consequent + 1 << " (1) : " << (rule.connective == Connective::kAnd ? 1 : 2) << "\n";
  }
  return out.str();
}

}  // namespace flcgen::interop::detail
