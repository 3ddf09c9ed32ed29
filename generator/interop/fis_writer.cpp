// Writes a Spec as a .fis file: the layout MATLAB's writefis uses, read by MATLAB, Octave's
// fuzzy-logic toolkit and fuzzylite's FisImporter; fuzzylite's own keys (Enabled, Default,
// LockPrevious, LockRange) and term types only where the spec needs them.
#include <algorithm>
#include <array>
#include <sstream>

#include "interop/interop_detail.hpp"

namespace flcgen::interop::detail {
namespace {

std::string params_text(const char* mf, const std::vector<double>& params) {
  std::string out = std::string("'") + mf + "',[";
  for (size_t k = 0; k < params.size(); ++k) out += (k ? " " : "") + number_text(params[k]);
  return out + "]";
}

// A term's type and MATLAB-order parameters: "'trimf',[0 0.5 1]".
//
// Under MATLAB's semantics a shoulder is MATLAB's linzmf / linsmf. A controller that clamps its
// inputs (fuzzylite's lock-range, flcgen's default) writes it as the trapezoid it is on the range:
// left_shoulder (a, b) as [s s a b], s = min(range min, a); right_shoulder (a, b) as [a b e e],
// e = max(range max, b), which MATLAB 2018 and Octave's toolkit read too. Octave's toolkit
// refuses a vertical edge (a < b < c of a trimf, a < b and c < d of a trapmf), so a vertical
// edge at or beyond the range limit has its foot moved outwards by the range's width: on the
// range the function is the same, the point on the edge included.
std::string mf_text(const Term& term, double lo, double hi, bool clamped, const std::string& what,
                    bool tsukamoto = false) {
  const auto& p = term.points;
  std::vector<double> params;
  const char* mf = "";
  // A Tsukamoto output reads its sets back at the rule's degree: a shoulder there is fuzzylite's
  // rampmf, not a trapezoid that only agrees on the range.
  if (tsukamoto && (term.shape == Shape::kLeftShoulder || term.shape == Shape::kRightShoulder) && p[0] != p[1]) {
    mf = "rampmf";
    params = term.shape == Shape::kRightShoulder ? std::vector<double>{p[0], p[1]} : std::vector<double>{p[1], p[0]};
    if (term.height != 1.0) params.push_back(term.height);
    return params_text(mf, params);
  }
  switch (term.shape) {
    case Shape::kTriangle:
    case Shape::kTrapezoid:
    case Shape::kLeftShoulder:
    case Shape::kRightShoulder: {
      if (!clamped && (term.shape == Shape::kLeftShoulder || term.shape == Shape::kRightShoulder)) {
        mf = term.shape == Shape::kLeftShoulder ? "linzmf" : "linsmf";
        params = {p[0], p[1]};
        break;
      }
      std::array<double, 4> t{};  // as a trapezoid a <= b <= c <= d
      switch (term.shape) {
        case Shape::kTriangle: t = {p[0], p[1], p[1], p[2]}; break;
        case Shape::kTrapezoid: t = {p[0], p[1], p[2], p[3]}; break;
        case Shape::kLeftShoulder: t = {std::min(lo, p[0]), std::min(lo, p[0]), p[0], p[1]}; break;
        default: t = {p[0], p[1], std::max(hi, p[1]), std::max(hi, p[1])}; break;
      }
      const bool moves = clamped || term.shape == Shape::kLeftShoulder || term.shape == Shape::kRightShoulder;
      const bool left_foot = moves && t[0] == t[1] && t[0] <= lo, right_foot = moves && t[2] == t[3] && t[3] >= hi;
      if (left_foot) t[0] -= hi - lo;
      if (right_foot) t[3] += hi - lo;
      if (term.shape == Shape::kTriangle && !left_foot && !right_foot) {
        mf = "trimf";
        params = {p[0], p[1], p[2]};
      } else {
        mf = "trapmf";
        params = {t[0], t[1], t[2], t[3]};
      }
      break;
    }
    case Shape::kDiscrete:
      mf = "discretemf";
      for (const auto& [x, y] : term.xy) {
        params.push_back(x);
        params.push_back(y);
      }
      break;
    case Shape::kGaussian: mf = "gaussmf"; params = {p[1], p[0]}; break;
    case Shape::kGaussian2: mf = "gauss2mf"; params = {p[1], p[0], p[3], p[2]}; break;
    case Shape::kBell: mf = "gbellmf"; params = {p[1], p[2], p[0]}; break;
    case Shape::kSigmoid: mf = "sigmf"; params = {p[1], p[0]}; break;
    case Shape::kSigmoidDifference: mf = "dsigmf"; params = {p[1], p[0], p[2], p[3]}; break;
    case Shape::kSigmoidProduct: mf = "psigmf"; params = {p[1], p[0], p[2], p[3]}; break;
    case Shape::kZShape: mf = "zmf"; params = {p[0], p[1]}; break;
    case Shape::kSShape: mf = "smf"; params = {p[0], p[1]}; break;
    case Shape::kPiShape: mf = "pimf"; params = {p[0], p[1], p[2], p[3]}; break;
    case Shape::kConcave: mf = "concavemf"; params = {p[0], p[1]}; break;
    case Shape::kCosine: mf = "cosinemf"; params = {p[0], p[1]}; break;
    case Shape::kSpike: mf = "spikemf"; params = {p[0], p[1]}; break;
    case Shape::kBinary: mf = "binarymf"; params = {p[0], p[1]}; break;
    case Shape::kConstant: return params_text("constant", {p[0]});
    case Shape::kFunction: return "'function',[" + term.function.text + "]";
  }
  if (term.height != 1.0) {
    if (term.shape == Shape::kLeftShoulder || term.shape == Shape::kRightShoulder || term.shape == Shape::kTriangle ||
        term.shape == Shape::kTrapezoid || term.shape == Shape::kDiscrete)
      params.push_back(term.height);
    else
      export_error(term.where, what + ": a height other than 1 has no .fis form for a " + std::string(shape_name(term.shape)));
  }
  return params_text(mf, params);
}

std::string range_text(double lo, double hi) { return "[" + number_text(lo) + " " + number_text(hi) + "]"; }

const char* fis_tnorm(TNorm op) {
  switch (op) {
    case TNorm::kMinimum: return "min";
    case TNorm::kProduct: return "prod";
    case TNorm::kBoundedDifference: return "bounded_difference";
    case TNorm::kDrasticProduct: return "drastic_product";
    case TNorm::kEinsteinProduct: return "einstein_product";
    case TNorm::kHamacherProduct: return "hamacher_product";
    case TNorm::kNilpotentMinimum: return "nilpotent_minimum";
  }
  return "?";
}

const char* fis_snorm(SNorm op) {
  switch (op) {
    case SNorm::kMaximum: return "max";
    case SNorm::kProbabilisticSum: return "probor";
    case SNorm::kUnboundedSum: return "sum";
    case SNorm::kBoundedSum: return "bounded_sum";
    case SNorm::kNormalizedSum: return "normalized_sum";
    case SNorm::kDrasticSum: return "drastic_sum";
    case SNorm::kEinsteinSum: return "einstein_sum";
    case SNorm::kHamacherSum: return "hamacher_sum";
    case SNorm::kNilpotentMaximum: return "nilpotent_maximum";
  }
  return "?";
}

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

// A .fis rule index: the term's, its hedges in the fraction, NOT in the sign.
std::string index_text(int term, const std::vector<Hedge>& hedges, bool complement, const SourceLocation& where) {
  bool negated = complement;
  double fraction = 0.0;
  std::vector<Hedge> rest = hedges;
  if (!rest.empty() && rest.front() == Hedge::kNot) {
    negated = true;
    rest.erase(rest.begin());
  }
  bool any = false;
  if (rest == std::vector<Hedge>{Hedge::kSeldom}) fraction = 0.01;
  else if (rest == std::vector<Hedge>{Hedge::kSomewhat}) fraction = 0.05;
  else if (rest == std::vector<Hedge>{Hedge::kVery}) fraction = 0.2;
  else if (rest == std::vector<Hedge>{Hedge::kExtremely}) fraction = 0.3;
  else if (rest == std::vector<Hedge>{Hedge::kVery, Hedge::kVery}) fraction = 0.4;
  else if (rest == std::vector<Hedge>{Hedge::kAny}) any = true;
  else if (!rest.empty())
    export_error(where, "these hedges have no .fis index (it holds not, and one of seldom, somewhat, very, extremely, "
                        "very very or any)");
  const double value = (any ? 0.99 : (term + 1) + fraction) * (negated ? -1.0 : 1.0);
  return number_text(value);
}

}  // namespace

std::string write_fis(const Spec& spec) {
  if (spec.semantics == Semantics::kFuzzylite)
    if (const std::optional<SourceLocation> at = power_hedge(spec))
      export_error(*at, "a hedge under fuzzylite's semantics is fuzzylite's function, and a .fis hedge is read as the "
                        "Octave toolkit's power of the degree by MATLAB-format tools (and by flcgen's import); the "
                        ".fis cannot say fuzzylite's (docs/spec.md#hedges)");
  const size_t n_out = spec.outputs.size();
  bool all_mamdani = true, all_sugeno = true, any_tsukamoto = false;
  for (const OutputVariable& output : spec.outputs) {
    all_mamdani = all_mamdani && output.kind == OutputKind::kMamdani;
    all_sugeno = all_sugeno && output.kind == OutputKind::kSugeno;
    any_tsukamoto = any_tsukamoto || output.kind == OutputKind::kTsukamoto;
  }
  if (any_tsukamoto && !std::all_of(spec.outputs.begin(), spec.outputs.end(),
                                    [](const OutputVariable& o) { return o.kind == OutputKind::kTsukamoto; }))
    export_error(spec.outputs[0].where, "a .fis system is mamdani, sugeno, hybrid or tsukamoto: Tsukamoto outputs "
                                        "cannot sit beside other kinds");
  const char* type = all_mamdani ? "mamdani" : all_sugeno ? "sugeno" : any_tsukamoto ? "tsukamoto" : "hybrid";
  if (spec.blocks.size() != 1)
    export_error(spec.blocks[1].where, "a .fis file has one set of methods for all its rules; this spec has " +
                                           std::to_string(spec.blocks.size()) + " rule blocks");
  const RuleBlock& block = spec.blocks[0];
  if (block.activation.kind != Activation::Kind::kGeneral || !block.enabled)
    export_error(block.where, "a .fis file fires every rule (fuzzylite's General activation), and this block does not");
  // One DefuzzMethod and one AggMethod for the whole system.
  std::optional<Defuzzifier> mamdani_defuzzifier, weighted_defuzzifier;
  std::optional<SNorm> aggregation;
  for (const OutputVariable& output : spec.outputs) {
    std::optional<Defuzzifier>& slot = output.kind == OutputKind::kMamdani ? mamdani_defuzzifier : weighted_defuzzifier;
    if (slot && *slot != output.defuzzifier)
      export_error(output.where, "output '" + output.name + "': a .fis file has one DefuzzMethod, and the outputs differ");
    slot = output.defuzzifier;
    if (output.kind == OutputKind::kMamdani) {
      if (aggregation && output.aggregation != aggregation)
        export_error(output.where, "output '" + output.name + "': a .fis file has one AggMethod, and the outputs differ");
      aggregation = output.aggregation;
      if (output.resolution != 101 || output.sampling != Sampling::kEndpoints)
        export_error(output.where, "output '" + output.name +
                                       "': MATLAB and Octave sample a Mamdani output at 101 points, both ends "
                                       "included, and the spec samples " + std::to_string(output.resolution) +
                                       (output.sampling == Sampling::kEndpoints ? " points (endpoints)" : " midpoints") +
                                       "; expected resolution: 101 and sampling: endpoints");
    }
  }
  if (mamdani_defuzzifier && weighted_defuzzifier && *weighted_defuzzifier != Defuzzifier::kWeightedAverage)
    export_error(spec.outputs[0].where, "a hybrid .fis file names the Mamdani outputs' DefuzzMethod; its Sugeno "
                                        "outputs must be weighted averages");
  if (!aggregation)
    for (const OutputVariable& output : spec.outputs)
      if (output.aggregation) aggregation = output.aggregation;
  const Defuzzifier defuzzifier = mamdani_defuzzifier ? *mamdani_defuzzifier : *weighted_defuzzifier;

  std::ostringstream out;
  out << "[System]\n"
      << "Name='" << written_name(spec) << "'\n"
      << "Type='" << type << "'\n"
      << "Version=2.0\n"
      << "NumInputs=" << spec.inputs.size() << "\n"
      << "NumOutputs=" << n_out << "\n"
      << "NumRules=" << spec.rules.size() << "\n"
      << "AndMethod='" << fis_tnorm(block.conjunction) << "'\n"
      << "OrMethod='" << fis_snorm(block.disjunction) << "'\n"
      << "ImpMethod='" << fis_tnorm(block.implication) << "'\n"
      << "AggMethod='" << (aggregation ? fis_snorm(*aggregation) : "sum") << "'\n"
      << "DefuzzMethod='" << defuzz_method(defuzzifier) << "'\n";

  for (size_t i = 0; i < spec.inputs.size(); ++i) {
    const InputVariable& input = spec.inputs[i];
    out << "\n[Input" << i + 1 << "]\n"
        << "Name='" << written_name(input) << "'\n";
    if (!input.enabled) out << "Enabled=0\n";
    out << "Range=" << range_text(input.min, input.max) << "\n"
        << "NumMFs=" << input.terms.size() << "\n";
    for (size_t t = 0; t < input.terms.size(); ++t) {
      const Term& term = input.terms[t];
      out << "MF" << t + 1 << "='" << written_name(term) << "':"
          << mf_text(term, input.min, input.max, input.lock_range, "term '" + term.name + "'") << "\n";
    }
  }
  for (size_t o = 0; o < n_out; ++o) {
    const OutputVariable& output = spec.outputs[o];
    out << "\n[Output" << o + 1 << "]\n"
        << "Name='" << written_name(output) << "'\n";
    if (!output.enabled) out << "Enabled=0\n";
    out << "Range=" << range_text(output.min, output.max) << "\n";
    // MATLAB answers the middle of the range when no rule fires; any other default is fuzzylite's key.
    const double middle = 0.5 * (output.min + output.max);
    if (!(output.default_value == middle)) out << "Default=" << number_text(output.default_value) << "\n";
    if (output.lock_previous) out << "LockPrevious=1\n";
    if (output.lock_range) out << "LockRange=1\n";
    out << "NumMFs=" << output.terms.size() << "\n";
    for (size_t t = 0; t < output.terms.size(); ++t) {
      const OutputTerm& term = output.terms[t];
      out << "MF" << t + 1 << "='" << written_name(term) << "':";
      switch (term.form) {
        case OutputTerm::Form::kSet:
          out << mf_text(term.set, output.min, output.max, spec.semantics != Semantics::kMatlab, "term '" + term.name + "'",
                         output.kind == OutputKind::kTsukamoto);
          break;
        case OutputTerm::Form::kConstant: out << "'constant',[" << number_text(term.value) << "]"; break;
        case OutputTerm::Form::kLinear:
          out << "'linear',[";
          for (double c : term.coefficients) out << number_text(c) << " ";
          out << number_text(term.value) << "]";
          break;
        case OutputTerm::Form::kFunction: out << "'function',[" << term.function.text << "]"; break;
      }
      out << "\n";
    }
  }

  out << "\n[Rules]\n";
  for (const Rule& rule : spec.rules) {
    if (!rule.enabled) export_error(rule.where, "a disabled rule has no .fis form");
    const std::optional<FlatAntecedent> flat = flat_antecedent(rule, spec.inputs.size());
    std::vector<std::string> antecedent(spec.inputs.size(), "0");
    bool any_or = false;
    if (flat) {
      any_or = flat->connective == FlatAntecedent::Connective::kOr;
      for (const Proposition& p : rule.antecedent.propositions)
        antecedent[static_cast<size_t>(p.variable)] = index_text(p.term, p.hedges, false, p.where);
    } else {
      // Hedged tests are still flat when each input is tested once with one connective.
      std::vector<bool> seen(spec.inputs.size(), false);
      bool and_seen = false, or_seen = false;
      for (const Antecedent::Step& step : rule.antecedent.steps) {
        and_seen = and_seen || step.kind == Antecedent::Step::Kind::kAnd;
        or_seen = or_seen || step.kind == Antecedent::Step::Kind::kOr;
      }
      if (and_seen && or_seen)
        export_error(rule.where, "a .fis rule joins all its tests by AND or all by OR; this one mixes them");
      any_or = or_seen;
      for (const Proposition& p : rule.antecedent.propositions) {
        if (p.on_output) export_error(p.where, "a .fis rule tests inputs only; this one tests an output");
        if (seen[static_cast<size_t>(p.variable)])
          export_error(p.where, "a .fis rule tests each input once; this one tests '" +
                                    spec.inputs[static_cast<size_t>(p.variable)].name + "' twice");
        seen[static_cast<size_t>(p.variable)] = true;
        antecedent[static_cast<size_t>(p.variable)] = index_text(p.term, p.hedges, false, p.where);
      }
    }
    std::vector<std::string> consequent(n_out, "0");
    for (const Conclusion& c : rule.conclusions) {
      if (spec.outputs[static_cast<size_t>(c.output)].kind == OutputKind::kMamdani && !c.hedges.empty() &&
          c.hedges.front() == Hedge::kNot)
        export_error(c.where, "a negative .fis consequent complements a Mamdani set (MATLAB); this conclusion's 'not' "
                              "applies to the rule's degree (fuzzylite) and has no .fis form");
      if (consequent[static_cast<size_t>(c.output)] != "0")
        export_error(c.where, "a .fis rule concludes once per output; this one concludes twice on '" +
                                  spec.outputs[static_cast<size_t>(c.output)].name + "'");
      consequent[static_cast<size_t>(c.output)] = index_text(c.term, c.hedges, c.complement, c.where);
    }
    for (size_t i = 0; i < antecedent.size(); ++i) out << (i ? " " : "") << antecedent[i];
    out << ",";
    for (const std::string& index : consequent) out << " " << index;
    out << " (" << number_text(rule.weight) << ") : " << (any_or ? 2 : 1) << "\n";
  }
  return out.str();
}

}  // namespace flcgen::interop::detail
