#include "lint/rule_lint.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "common/number_format.hpp"
#include "fuzzy/engine.hpp"
#include "fuzzy/membership.hpp"

namespace flcgen {
namespace {

// A finding about the spec as a whole rather than one line of it.
LintFinding spec_wide(LintFinding::Severity severity, const Spec& spec, std::string message) {
  LintFinding finding;
  finding.severity = severity;
  finding.where.file = spec.source_path;
  finding.message = std::move(message);
  return finding;
}

// Points that stand for every region of one input where the set of active terms is constant:
// each breakpoint, and the midpoint of each gap between neighbouring breakpoints. A smooth term
// contributes the ends of its support instead (its parameters are no breakpoints).
std::vector<double> probe_points(const InputVariable& input) {
  std::set<double> edges = {input.min, input.max};
  for (const Term& term : input.terms) {
    if (term.piecewise_linear()) {
      for (double point : term.breakpoints())
        if (point >= input.min && point <= input.max) edges.insert(point);
      continue;
    }
    const Support s = support(term, input.min, input.max);
    for (double edge : {s.lo, s.hi})
      if (edge >= input.min && edge <= input.max) edges.insert(edge);
  }
  std::vector<double> points(edges.begin(), edges.end());
  std::vector<double> probes;
  for (size_t i = 0; i < points.size(); ++i) {
    probes.push_back(points[i]);
    if (i + 1 < points.size()) probes.push_back(0.5 * (points[i] + points[i + 1]));
  }
  return probes;
}

// Per output: a point of the input domain where no rule concluding on it fires. With a number
// as its default the output silently falls back to it there: an error. With NaN (fuzzylite's
// `default: nan`) or lock_previous that is the controller's stated meaning: a warning.
void lint_coverage(const Spec& spec, std::vector<LintFinding>& findings) {
  const Engine engine(spec);
  std::vector<std::vector<double>> probes;
  size_t total = 1;
  for (const InputVariable& input : spec.inputs) {
    probes.push_back(probe_points(input));
    total *= probes.back().size();
  }
  constexpr size_t kMaxProbes = 4'000'000;
  if (total > kMaxProbes) {
    findings.push_back(spec_wide(LintFinding::Severity::kWarning, spec,
                        "coverage not checked: " + std::to_string(total) + " probe points is more than " +
                            std::to_string(kMaxProbes)));
    return;
  }
  // The probes times the engine's work per point: with thousands of terms and rules a few probe
  // points already take minutes.
  constexpr double kMaxOperations = 2e9;
  const double operations = static_cast<double>(total) * engine.weight_cost();
  if (operations > kMaxOperations) {
    findings.push_back(spec_wide(LintFinding::Severity::kWarning, spec,
                        "coverage not checked: " + std::to_string(total) + " probe points of " +
                            std::to_string(static_cast<long long>(engine.weight_cost())) +
                            " operations each is more than " + std::to_string(static_cast<long long>(kMaxOperations)) +
                            " operations"));
    return;
  }
  const size_t outputs = spec.outputs.size();
  std::vector<size_t> gaps(outputs, 0);
  std::vector<std::string> first_gap(outputs);
  std::vector<size_t> pick(spec.inputs.size(), 0);
  std::vector<double> x(spec.inputs.size());
  for (size_t done = 0; done < total; ++done) {
    for (size_t i = 0; i < x.size(); ++i) x[i] = probes[i][pick[i]];
    for (size_t o = 0; o < outputs; ++o) {
      if (engine.fires(x.data(), static_cast<int>(o))) continue;
      if (gaps[o]++ == 0)
        for (size_t i = 0; i < x.size(); ++i)
          first_gap[o] += (i ? ", " : "") + spec.inputs[i].name + " = " + format_number(x[i]);
    }
    for (size_t i = x.size(); i-- > 0;) {
      if (++pick[i] < probes[i].size()) break;
      pick[i] = 0;
    }
  }
  for (size_t o = 0; o < outputs; ++o) {
    if (gaps[o] == 0) continue;
    const OutputVariable& output = spec.outputs[o];
    const bool stated = output.default_value != output.default_value || output.lock_previous;
    const std::string fallback =
        output.lock_previous ? "keeps its previous value (lock_previous), NaN before the first"
        : output.default_value != output.default_value ? "is NaN (its default)"
                                                       : "falls back to the default " + format_number(output.default_value);
    findings.push_back(spec_wide(stated ? LintFinding::Severity::kWarning : LintFinding::Severity::kError, spec,
                                 "no rule " + std::string(outputs > 1 ? "for output '" + output.name + "' " : "") +
                                     "fires at " + first_gap[o] + " (" + std::to_string(gaps[o]) + " of " +
                                     std::to_string(total) + " probe points; the output " + fallback + ")"));
  }
}

struct Cell {
  const Rule* rule;
  double value;
};

// "rule (heading_error SL, velocity M) -> R"
std::string flat_rule_text(const Spec& spec, const FlatAntecedent& flat, const OutputVariable& output, int term) {
  std::string out = "rule (";
  bool first = true;
  for (size_t i = 0; i < spec.inputs.size(); ++i) {
    if (flat.terms[i] == Rule::kAnyTerm) continue;
    out += (first ? "" : ", ") + spec.inputs[i].name + " " + spec.inputs[i].terms[static_cast<size_t>(flat.terms[i])].name;
    first = false;
  }
  return out + ") -> " + output.terms[static_cast<size_t>(term)].name;
}

int sign(double v) { return (v > 0) - (v < 0); }

// The centroid of a membership function over [lo, hi], at 1000 midpoints (NaN when it is 0 there).
double sampled_centroid(const Term& term, double lo, double hi) {
  constexpr int kSamples = 1000;
  double moment = 0.0, area = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const double x = lo + (i + 0.5) * (hi - lo) / kSamples;
    const double mu = membership(term, x);
    moment += mu * x;
    area += mu;
  }
  return moment / area;
}

// Where a term lies along its input, to order the terms: the middle of its breakpoints, or for a
// smooth term its centroid over the input's range.
double term_center(const Term& term, const InputVariable& input) {
  const std::vector<double> points = term.breakpoints();
  if (!points.empty()) return 0.5 * (points.front() + points.back());
  return sampled_centroid(term, input.min, input.max);
}

// The number the monotonicity lint compares for each output term: the constant, or a set's
// centroid over the output's range. Empty when the terms have no one value (linear, formulas).
std::vector<double> output_term_values(const OutputVariable& output) {
  std::vector<double> values;
  for (const OutputTerm& term : output.terms) {
    if (term.form == OutputTerm::Form::kSet)
      values.push_back(sampled_centroid(term.set, output.min, output.max));
    else if (term.form == OutputTerm::Form::kConstant)
      values.push_back(term.value);
    else
      return {};
  }
  return values;
}

// Longest subsequence of values that is non-decreasing (direction +1) or non-increasing (-1);
// returns which positions it keeps. Of equally long ones it keeps the one that ends first, each
// element after the earliest predecessor that is as long: a Fenwick tree over the values' ranks
// finds that predecessor in O(log n), so a line of tens of thousands of terms is no quadratic
// wait. A NaN (a set with no area) extends nothing and is extended by nothing.
std::vector<bool> longest_monotone(const std::vector<double>& values, int direction) {
  const size_t n = values.size();
  std::vector<double> ranked;
  for (double v : values)
    if (v == v) ranked.push_back(v * direction);
  std::sort(ranked.begin(), ranked.end());
  ranked.erase(std::unique(ranked.begin(), ranked.end()), ranked.end());
  // best[r]: the longest run ending at a value of rank <= r so far, and the earliest index that
  // ends one (stored negated, so that a larger pair is the better one).
  std::vector<std::pair<int, int>> best(ranked.size() + 1, {0, 1});
  std::vector<int> length(n, 1), previous(n, -1);
  for (size_t i = 0; i < n; ++i) {
    if (values[i] != values[i]) continue;
    const size_t rank = static_cast<size_t>(std::lower_bound(ranked.begin(), ranked.end(), values[i] * direction) -
                                            ranked.begin()) + 1;
    std::pair<int, int> longest{0, 1};
    for (size_t r = rank; r > 0; r -= r & (~r + 1)) longest = std::max(longest, best[r]);
    if (longest.first > 0) {
      length[i] = longest.first + 1;
      previous[i] = -longest.second;
    }
    const std::pair<int, int> entry{length[i], -static_cast<int>(i)};
    for (size_t r = rank; r < best.size(); r += r & (~r + 1)) best[r] = std::max(best[r], entry);
  }
  std::vector<bool> kept(n, false);
  int at = static_cast<int>(std::max_element(length.begin(), length.end()) - length.begin());
  for (; at >= 0; at = previous[static_cast<size_t>(at)]) kept[static_cast<size_t>(at)] = true;
  return kept;
}

// Lines of one output's rule grid along each input axis (the other inputs' terms fixed). A cell
// is flagged when it is the odd one out of its line: the rest of the line is monotone without it,
// or every other cell of the line turns the other way (output of the opposite sign).
// Only a complete grid of plain AND rules (one per combination of terms) is checked.
void lint_monotonicity(const Spec& spec, int output_index, std::vector<LintFinding>& findings) {
  const OutputVariable& output = spec.outputs[static_cast<size_t>(output_index)];
  const std::vector<double> term_value = output_term_values(output);
  if (term_value.empty()) return;
  const size_t n = spec.inputs.size();
  std::map<std::vector<int>, std::pair<const Rule*, int>> grid;  // -> rule, output term
  size_t combinations = 1;
  for (const InputVariable& input : spec.inputs) combinations *= input.terms.size();
  for (const Rule& rule : spec.rules) {
    const auto conclusion = std::find_if(rule.conclusions.begin(), rule.conclusions.end(),
                                         [&](const Conclusion& c) { return c.output == output_index; });
    if (conclusion == rule.conclusions.end()) continue;
    const std::optional<FlatAntecedent> flat = flat_antecedent(rule, n);
    if (!flat || flat->connective != FlatAntecedent::Connective::kAnd || !conclusion->hedges.empty() ||
        std::find(flat->terms.begin(), flat->terms.end(), Rule::kAnyTerm) != flat->terms.end() ||
        std::find(flat->negated.begin(), flat->negated.end(), true) != flat->negated.end())
      return;
    grid[flat->terms] = {&rule, conclusion->term};
  }
  if (grid.size() != combinations) return;  // monotonicity is defined on a complete grid only

  // Terms in the order they lie along each axis (by the middle of their breakpoints).
  std::vector<std::vector<int>> order(n);
  for (size_t i = 0; i < n; ++i) {
    const auto& terms = spec.inputs[i].terms;
    for (size_t t = 0; t < terms.size(); ++t) order[i].push_back(static_cast<int>(t));
    std::vector<double> centers;
    for (const Term& term : terms) centers.push_back(term_center(term, spec.inputs[i]));
    const auto center = [&](int t) { return centers[static_cast<size_t>(t)]; };
    std::stable_sort(order[i].begin(), order[i].end(), [&](int a, int b) { return center(a) < center(b); });
  }

  std::map<const Rule*, std::vector<std::string>> reasons;
  for (size_t axis = 0; axis < n; ++axis) {
    const InputVariable& along = spec.inputs[axis];
    std::vector<int> fixed(n, 0);
    for (;;) {
      std::vector<Cell> line;
      for (int t : order[axis]) {
        std::vector<int> key = fixed;
        key[axis] = t;
        const auto& [rule, term] = grid.at(key);
        line.push_back({rule, term_value[static_cast<size_t>(term)]});
      }
      std::string where_line;
      for (size_t i = 0; i < n; ++i)
        if (i != axis)
          where_line += (where_line.empty() ? "" : ", ") + spec.inputs[i].name + " " +
                        spec.inputs[i].terms[static_cast<size_t>(fixed[i])].name;
      const std::string of_line = where_line.empty() ? "" : " of " + where_line;  // one input: the line is the table

      std::vector<double> values;
      for (const Cell& c : line) values.push_back(c.value);
      const std::vector<bool> up = longest_monotone(values, +1), down = longest_monotone(values, -1);
      const long kept_up = std::count(up.begin(), up.end(), true), kept_down = std::count(down.begin(), down.end(), true);
      if (std::max(kept_up, kept_down) < static_cast<long>(values.size()) && kept_up != kept_down &&
          std::max(kept_up, kept_down) >= 3) {
        const std::vector<bool>& kept = kept_up > kept_down ? up : down;
        for (size_t k = 0; k < line.size(); ++k)
          if (!kept[k])
            reasons[line[k].rule].push_back("along " + along.name + ", the other " + std::to_string(line.size() - 1) +
                                            " cells" + of_line + " are " +
                                            (kept_up > kept_down ? "non-decreasing" : "non-increasing"));
      }
      int positive = 0, negative = 0;  // counted once per line: per cell it was quadratic in the line
      for (const Cell& c : line) {
        positive += sign(c.value) > 0;
        negative += sign(c.value) < 0;
      }
      for (size_t k = 0; k < line.size(); ++k) {
        const int s = sign(line[k].value);
        const int same = (s > 0 ? positive : negative) - 1, opposite = s > 0 ? negative : positive;
        if (s != 0 && same == 0 && opposite >= 2)
          reasons[line[k].rule].push_back("every other cell" + of_line + " turns the other way (" +
                                          (s > 0 ? "negative" : "positive") + " " + output.name + ")");
      }

      size_t i = 0;
      for (; i < n; ++i) {
        if (i == axis) continue;
        if (++fixed[i] < static_cast<int>(spec.inputs[i].terms.size())) break;
        fixed[i] = 0;
      }
      if (i == n) break;
    }
  }
  for (const Rule& rule : spec.rules) {
    auto found = reasons.find(&rule);
    if (found == reasons.end()) continue;
    const FlatAntecedent flat = *flat_antecedent(rule, n);
    const int term = std::find_if(rule.conclusions.begin(), rule.conclusions.end(),
                                  [&](const Conclusion& c) { return c.output == output_index; })->term;
    std::string message = flat_rule_text(spec, flat, output, term) + " (" +
                          (output.kind != OutputKind::kSugeno ? "centroid " : "") +
                          format_number(term_value[static_cast<size_t>(term)]) +
                          ") breaks the monotone pattern of the rule table: ";
    for (size_t k = 0; k < found->second.size(); ++k) message += (k ? "; " : "") + found->second[k];
    findings.push_back({LintFinding::Severity::kWarning, rule.where, message});
  }
}

void lint_unused(const Spec& spec, std::vector<LintFinding>& findings) {
  std::vector<std::vector<bool>> input_used(spec.inputs.size()), output_used(spec.outputs.size());
  for (size_t i = 0; i < spec.inputs.size(); ++i) input_used[i].assign(spec.inputs[i].terms.size(), false);
  for (size_t o = 0; o < spec.outputs.size(); ++o) output_used[o].assign(spec.outputs[o].terms.size(), false);
  for (const Rule& rule : spec.rules) {
    for (const Proposition& p : rule.antecedent.propositions) {
      if (!p.hedges.empty() && p.hedges.back() == Hedge::kAny) continue;
      (p.on_output ? output_used : input_used)[static_cast<size_t>(p.variable)][static_cast<size_t>(p.term)] = true;
    }
    for (const Conclusion& c : rule.conclusions) output_used[static_cast<size_t>(c.output)][static_cast<size_t>(c.term)] = true;
  }
  for (size_t i = 0; i < spec.inputs.size(); ++i)
    for (size_t t = 0; t < spec.inputs[i].terms.size(); ++t)
      if (!input_used[i][t])
        findings.push_back({LintFinding::Severity::kWarning, spec.inputs[i].terms[t].where,
                            "term '" + spec.inputs[i].terms[t].name + "' of input '" + spec.inputs[i].name +
                                "' is not used by any rule"});
  for (size_t o = 0; o < spec.outputs.size(); ++o)
    for (size_t t = 0; t < spec.outputs[o].terms.size(); ++t)
      if (!output_used[o][t])
        findings.push_back({LintFinding::Severity::kWarning, spec.outputs[o].terms[t].where,
                            "output term '" + spec.outputs[o].terms[t].name + "'" +
                                (spec.outputs.size() > 1 ? " of output '" + spec.outputs[o].name + "'" : "") +
                                " is not used by any rule"});
}

}  // namespace

std::string LintFinding::str() const {
  return where.str() + ": " + (severity == Severity::kError ? "error: " : "warning: ") + message;
}

std::vector<LintFinding> lint_spec(const Spec& spec) {
  std::vector<LintFinding> findings;
  lint_coverage(spec, findings);
  for (size_t o = 0; o < spec.outputs.size(); ++o) lint_monotonicity(spec, static_cast<int>(o), findings);
  lint_unused(spec, findings);
  return findings;
}

}  // namespace flcgen
