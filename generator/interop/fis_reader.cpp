// MATLAB / Octave .fis: [System], [Input<k>], [Output1] and [Rules] sections of `Key=value` lines.
// The mapping onto flcgen's model is in docs/interop.md.
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>

#include "fuzzy/membership.hpp"
#include "interop/interop_detail.hpp"

namespace flcgen::interop::detail {
namespace {

// A MATLAB membership function: its name, our shape, and for each of our parameters (in
// Term::points order) the index of the MATLAB parameter that holds it.
struct FisShape {
  const char* mf;
  Shape shape;
  std::array<int, 4> order;
};
constexpr FisShape kFisShapes[] = {
    {"trimf", Shape::kTriangle, {0, 1, 2, 0}},           {"trapmf", Shape::kTrapezoid, {0, 1, 2, 3}},
    {"gaussmf", Shape::kGaussian, {1, 0, 0, 0}},         {"gauss2mf", Shape::kGaussian2, {1, 0, 3, 2}},
    {"gbellmf", Shape::kBell, {2, 0, 1, 0}},             {"sigmf", Shape::kSigmoid, {1, 0, 0, 0}},
    {"dsigmf", Shape::kSigmoidDifference, {1, 0, 2, 3}}, {"psigmf", Shape::kSigmoidProduct, {1, 0, 2, 3}},
    {"zmf", Shape::kZShape, {0, 1, 0, 0}},               {"smf", Shape::kSShape, {0, 1, 0, 0}},
    {"pimf", Shape::kPiShape, {0, 1, 2, 3}},
};

// The k of [Input<k>], [Output<k>] and MF<k>: digits, no leading zero. Past kMaxIndex (which also
// bounds NumInputs, NumMFs, ...) it is an error at the token rather than std::stoi's out_of_range.
constexpr int kMaxIndex = 1'000'000;
std::optional<int> index_of(const std::string& digits) {
  int index = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
  if (error != std::errc() || end != digits.data() + digits.size() || index > kMaxIndex) return std::nullopt;
  return index;
}

// A value and the token where it starts, for messages.
struct TextValue {
  Token token;
  std::string text;
};
struct NumberValue {
  Token token;
  double value = 0.0;
};
struct MfDraft {
  Token key, name_token, type_token, params_token;
  std::string name, type;
  std::vector<double> params;
};
struct VariableDraft {
  Token header;
  std::optional<TextValue> name;
  std::optional<NumberValue> range_min;  // token: the '[' of the range
  double range_max = 0.0;
  std::optional<NumberValue> num_mfs;
  std::map<int, MfDraft> mfs;
};
struct RuleDraft {
  Token first;
  std::vector<NumberValue> antecedent, consequent;
  NumberValue weight, connection;
};

class FisReader {
 public:
  FisReader(const std::string& text, const std::string& path)
      : cursor_(tokenize(text, path, {"%#", false, false, true, true}), path) {}

  Spec read() {
    parse();
    return build();
  }

 private:
  // ---- the text ----
  void parse() {
    std::string section;
    Token section_token;
    cursor_.skip_newlines();
    while (!cursor_.at_end()) {
      const Token& first = cursor_.peek();
      if (first.is_symbol("[")) {
        cursor_.next();
        section_token = cursor_.expect_word("a section name ([System], [Input1], [Output1], [Rules])");
        section = section_token.text;
        cursor_.expect_symbol("]");
        cursor_.expect_line_end();
        open_section(section, section_token);
      } else if (section.empty()) {
        cursor_.expected(first, "a section header such as [System]");
      } else if (section == "Rules") {
        parse_rule();
      } else {
        parse_entry(section);
      }
      cursor_.skip_newlines();
    }
    if (!system_seen_) cursor_.fail(cursor_.peek(), "missing [System] section; expected a MATLAB .fis file");
  }

  void open_section(const std::string& section, const Token& token) {
    const auto duplicate = [&] { cursor_.fail(token, "duplicate section [" + section + "]"); };
    if (section == "System") {
      if (system_seen_) duplicate();
      system_seen_ = true;
      return;
    }
    if (section == "Rules") {
      if (rules_seen_) duplicate();
      rules_seen_ = true;
      rules_token_ = token;
      return;
    }
    for (const char* kind : {"Input", "Output"}) {
      const std::string prefix = kind;
      if (section.rfind(prefix, 0) == 0 && section.size() > prefix.size()) {
        const std::string digits = section.substr(prefix.size());
        if (digits.find_first_not_of("0123456789") == std::string::npos && digits[0] != '0') {
          const std::optional<int> parsed = index_of(digits);
          if (!parsed)
            cursor_.fail(token, "section [" + section + "]: index " + digits + " is too large; expected at most " +
                                    std::to_string(kMaxIndex));
          const int index = *parsed;
          auto& variables = prefix == "Input" ? inputs_ : outputs_;
          if (variables.count(index)) duplicate();
          variables[index].header = token;
          return;
        }
      }
    }
    cursor_.fail(token, "unknown section [" + section + "]; expected System, Input<k>, Output<k> or Rules");
  }

  TextValue string_value(const std::string& key) {
    const Token& token = cursor_.peek();
    if (token.kind != Token::Kind::kString) cursor_.expected(token, key + ": a quoted string");
    cursor_.next();
    return {token, token.text};
  }

  NumberValue number_value(const std::string& key) {
    const Token token = cursor_.peek();
    return {token, cursor_.expect_number(key)};
  }

  int integer_value(const std::string& key) {
    const NumberValue value = number_value(key);
    if (value.value != std::floor(value.value) || value.value < 0 || value.value > 1e6)
      cursor_.fail(value.token, key + ": expected a whole number, got " + value.token.text);
    return static_cast<int>(value.value);
  }

  std::vector<double> number_list(const std::string& key, Token* open) {
    *open = cursor_.peek();
    cursor_.expect_symbol("[");
    std::vector<double> values;
    while (!cursor_.peek().is_symbol("]")) {
      if (cursor_.peek().at_line_end()) cursor_.expected(cursor_.peek(), key + ": a number or ']'");
      values.push_back(cursor_.expect_number(key));
      if (cursor_.peek().is_symbol(",")) cursor_.next();
    }
    cursor_.next();
    return values;
  }

  void parse_entry(const std::string& section) {
    const Token key = cursor_.expect_word("a key (Name=..., ...)");
    cursor_.expect_symbol("=");
    const auto seen = [&](bool already) {
      if (already) cursor_.fail(key, "duplicate key '" + key.text + "' in [" + section + "]");
    };
    if (section == "System") {
      const std::string& k = key.text;
      if (k == "Name") {
        seen(system_name_.has_value());
        system_name_ = string_value(k);
      } else if (k == "Type" || k == "AndMethod" || k == "OrMethod" || k == "ImpMethod" || k == "AggMethod" ||
                 k == "DefuzzMethod") {
        seen(methods_.count(k) > 0);
        methods_[k] = string_value(k);
      } else if (k == "Version") {
        number_value(k);
      } else if (k == "NumInputs" || k == "NumOutputs" || k == "NumRules") {
        seen(counts_.count(k) > 0);
        const Token token = cursor_.peek();
        counts_[k] = {token, static_cast<double>(integer_value(k))};
      } else {
        cursor_.fail(key, "unknown key '" + k + "' in [System]; expected one of Name, Type, Version, NumInputs, "
                          "NumOutputs, NumRules, AndMethod, OrMethod, ImpMethod, AggMethod, DefuzzMethod");
      }
    } else {
      const bool input = section.rfind("Input", 0) == 0;
      VariableDraft& variable = (input ? inputs_ : outputs_)[*index_of(section.substr(input ? 5 : 6))];  // checked by open_section
      const std::string& k = key.text;
      if (k == "Name") {
        seen(variable.name.has_value());
        variable.name = string_value(k);
      } else if (k == "Range") {
        seen(variable.range_min.has_value());
        Token open;
        const std::vector<double> range = number_list(k, &open);
        if (range.size() != 2) cursor_.fail(open, "Range: expected [min max], got " + std::to_string(range.size()) + " numbers");
        if (!(range[0] < range[1]))
          cursor_.fail(open, "Range: expected [min max] with min < max, got [" + number_text(range[0]) + " " +
                                 number_text(range[1]) + "]");
        variable.range_min = NumberValue{open, range[0]};
        variable.range_max = range[1];
      } else if (k == "NumMFs") {
        seen(variable.num_mfs.has_value());
        const Token token = cursor_.peek();
        variable.num_mfs = NumberValue{token, static_cast<double>(integer_value(k))};
      } else if (k.rfind("MF", 0) == 0 && k.size() > 2 && k.find_first_not_of("0123456789", 2) == std::string::npos &&
                 k[2] != '0') {
        const std::optional<int> parsed = index_of(k.substr(2));
        if (!parsed)
          cursor_.fail(key, k + ": index " + k.substr(2) + " is too large; expected at most " + std::to_string(kMaxIndex));
        const int index = *parsed;
        seen(variable.mfs.count(index) > 0);
        MfDraft mf;
        mf.key = key;
        const TextValue name = string_value(k);
        mf.name_token = name.token;
        mf.name = name.text;
        cursor_.expect_symbol(":");
        const TextValue type = string_value(k + " type");
        mf.type_token = type.token;
        mf.type = type.text;
        cursor_.expect_symbol(",");
        mf.params = number_list(k, &mf.params_token);
        variable.mfs[index] = mf;
      } else {
        cursor_.fail(key, "unknown key '" + k + "' in [" + section + "]; expected one of Name, Range, NumMFs, MF<k>");
      }
    }
    cursor_.expect_line_end();
  }

  void parse_rule() {
    RuleDraft rule;
    rule.first = cursor_.peek();
    while (cursor_.peek().kind == Token::Kind::kNumber) rule.antecedent.push_back(number_value("rule antecedent"));
    if (!cursor_.peek().is_symbol(",")) cursor_.expected(cursor_.peek(), "a term index or ',' after the antecedent");
    cursor_.next();
    while (cursor_.peek().kind == Token::Kind::kNumber) rule.consequent.push_back(number_value("rule consequent"));
    cursor_.expect_symbol("(");
    rule.weight = number_value("rule weight");
    cursor_.expect_symbol(")");
    cursor_.expect_symbol(":");
    rule.connection = number_value("rule connection");
    cursor_.expect_line_end();
    rules_.push_back(rule);
  }

  // ---- the model ----
  const TextValue& method(const char* key, const std::string& fallback) {
    if (!methods_.count(key)) {
      Token at;
      at.line = 1;
      at.column = 1;
      methods_[key] = {at, fallback};
    }
    return methods_[key];
  }

  [[noreturn]] void bad_choice(const TextValue& value, const std::string& key, const std::string& choices,
                               const std::string& why = "") {
    cursor_.fail(value.token, key + "='" + value.text + "'" + why + " is not supported; expected one of " + choices);
  }

  Term read_mf(const MfDraft& mf, const std::string& owner, double lo, double hi) {
    Term term;
    term.name = sanitized_name(mf.name);
    term.where = cursor_.where(mf.name_token);
    for (const FisShape& shape : kFisShapes) {
      if (mf.type != shape.mf) continue;
      term.shape = shape.shape;
      const int count = shape_point_count(shape.shape);
      if (static_cast<int>(mf.params.size()) != count)
        cursor_.fail(mf.params_token, mf.key.text + " '" + mf.name + "' of " + owner + ": " + mf.type + " takes " +
                                          std::to_string(count) + " parameters, got " + std::to_string(mf.params.size()));
      for (int k = 0; k < count; ++k) term.points[static_cast<size_t>(k)] = mf.params[static_cast<size_t>(shape.order[static_cast<size_t>(k)])];
      if (shape.shape == Shape::kSigmoidDifference) check_dsigmf(mf, term, owner, lo, hi);
      return term;
    }
    cursor_.fail(mf.type_token, mf.key.text + " '" + mf.name + "' of " + owner + ": membership function '" + mf.type +
                                    "' is not supported; expected one of trimf, trapmf, gaussmf, gauss2mf, gbellmf, "
                                    "sigmf, dsigmf, psigmf, zmf, smf, pimf");
  }

  // MATLAB's dsigmf is the plain difference of two sigmoids, flcgen's (fuzzylite's) its absolute
  // value: the same wherever MATLAB's is not negative, which is checked on the variable's range.
  void check_dsigmf(const MfDraft& mf, const Term& term, const std::string& owner, double lo, double hi) {
    const auto& p = term.points;
    for (int k = 0; k <= 1000; ++k) {
      const double x = lo + (hi - lo) * k / 1000.0;
      const double difference = membership_detail::logistic(p[1], p[0], x) - membership_detail::logistic(p[2], p[3], x);
      if (difference < 0.0)
        cursor_.fail(mf.params_token, mf.key.text + " '" + mf.name + "' of " + owner + ": dsigmf is negative at x = " +
                                          number_text(x) + " (" + number_text(difference) +
                                          "); flcgen's sigmoid_difference is |difference|, so it cannot represent "
                                          "this term exactly");
    }
  }

  std::vector<MfDraft> ordered_mfs(const VariableDraft& variable, const std::string& owner) {
    std::vector<MfDraft> mfs;
    int expected_index = 1;
    for (const auto& [index, mf] : variable.mfs) {
      if (index != expected_index)
        cursor_.fail(mf.key, owner + ": " + mf.key.text + " follows MF" + std::to_string(expected_index - 1) +
                                 "; expected MF" + std::to_string(expected_index));
      ++expected_index;
      mfs.push_back(mf);
    }
    if (variable.num_mfs && static_cast<int>(variable.num_mfs->value) != static_cast<int>(mfs.size()))
      cursor_.fail(variable.num_mfs->token, owner + ": NumMFs=" + variable.num_mfs->token.text + " but " +
                                               std::to_string(mfs.size()) + " MF lines follow; expected NumMFs=" +
                                               std::to_string(mfs.size()));
    if (mfs.empty()) cursor_.fail(variable.header, owner + ": expected at least one MF<k> line");
    return mfs;
  }

  void variable_basics(const VariableDraft& variable, std::string* name, double* lo, double* hi) {
    if (!variable.name) cursor_.fail(variable.header, std::string("[") + variable.header.text + "]: missing Name");
    if (!variable.range_min) cursor_.fail(variable.header, std::string("[") + variable.header.text + "]: missing Range");
    *name = sanitized_name(variable.name->text);
    *lo = variable.range_min->value;
    *hi = variable.range_max;
  }

  Spec build() {
    Spec spec;
    spec.source_path = cursor_.path();
    spec.name = sanitized_name(system_name_ ? system_name_->text : file_stem(cursor_.path()));
    if (!methods_.count("Type")) cursor_.fail(cursor_.peek(), "[System]: missing Type; expected 'mamdani' or 'sugeno'");
    const TextValue& type = methods_["Type"];
    const bool mamdani = type.text == "mamdani";
    if (!mamdani && type.text != "sugeno") bad_choice(type, "Type", "mamdani, sugeno");

    if (counts_.count("NumOutputs") && counts_["NumOutputs"].value != 1)
      cursor_.fail(counts_["NumOutputs"].token, "NumOutputs=" + counts_["NumOutputs"].token.text +
                                                    ": flcgen controllers have exactly one output; expected 1");
    if (outputs_.size() > 1) {
      const auto second = std::next(outputs_.begin());
      cursor_.fail(second->second.header, "[" + second->second.header.text +
                                              "]: flcgen controllers have exactly one output; expected only [Output1]");
    }
    if (outputs_.empty() || !outputs_.count(1)) cursor_.fail(cursor_.peek(), "missing [Output1] section");
    int expected_input = 1;
    for (const auto& [index, variable] : inputs_) {
      if (index != expected_input)
        cursor_.fail(variable.header, "[" + variable.header.text + "] follows [Input" +
                                          std::to_string(expected_input - 1) + "]; expected [Input" +
                                          std::to_string(expected_input) + "]");
      ++expected_input;
    }
    if (inputs_.empty()) cursor_.fail(cursor_.peek(), "missing [Input1] section; expected at least one input");
    if (counts_.count("NumInputs") && static_cast<size_t>(counts_["NumInputs"].value) != inputs_.size())
      cursor_.fail(counts_["NumInputs"].token, "NumInputs=" + counts_["NumInputs"].token.text + " but the file has " +
                                                   std::to_string(inputs_.size()) + " [Input<k>] sections; expected NumInputs=" +
                                                   std::to_string(inputs_.size()));

    for (const auto& [index, draft] : inputs_) {
      InputVariable input;
      input.where = cursor_.where(draft.header);
      variable_basics(draft, &input.name, &input.min, &input.max);
      for (const MfDraft& mf : ordered_mfs(draft, "input '" + input.name + "'")) {
        input.terms.push_back(read_mf(mf, "input '" + input.name + "'", input.min, input.max));
        for (size_t t = 0; t + 1 < input.terms.size(); ++t)
          if (input.terms[t].name == input.terms.back().name)
            cursor_.fail(mf.name_token, mf.key.text + " '" + mf.name + "' of input '" + input.name + "' is '" +
                                            input.terms.back().name +
                                            "' as a flcgen name, as is an earlier term's; expected distinct names");
      }
      for (const InputVariable& earlier : spec.inputs)
        if (earlier.name == input.name)
          cursor_.fail(draft.name->token, "input name '" + draft.name->text + "' is '" + input.name +
                                              "' as a flcgen name, as is an earlier input's; expected distinct names");
      spec.inputs.push_back(input);
    }

    const VariableDraft& out = outputs_.at(1);
    OutputVariable& output = spec.output;
    output.where = cursor_.where(out.header);
    variable_basics(out, &output.name, &output.min, &output.max);
    // MATLAB's evalfis answers the middle of the output range when no rule fires.
    output.default_value = 0.5 * (output.min + output.max);
    const std::string owner = "output '" + output.name + "'";
    const std::vector<MfDraft> mfs = ordered_mfs(out, owner);
    bool any_linear = false;
    for (const MfDraft& mf : mfs) any_linear = any_linear || mf.type == "linear";
    output.kind = mamdani ? OutputKind::kMamdani : any_linear ? OutputKind::kLinear : OutputKind::kConstant;
    for (const MfDraft& mf : mfs) {
      OutputTerm term;
      term.name = sanitized_name(mf.name);
      term.where = cursor_.where(mf.name_token);
      if (mamdani) {
        if (mf.type == "constant" || mf.type == "linear")
          cursor_.fail(mf.type_token, mf.key.text + " '" + mf.name + "' of " + owner + ": a '" + mf.type +
                                          "' output belongs to a Sugeno system; expected a membership function "
                                          "(Type='mamdani')");
        term.set = read_mf(mf, owner, output.min, output.max);
      } else if (mf.type == "constant") {
        if (mf.params.size() != 1)
          cursor_.fail(mf.params_token, mf.key.text + " '" + mf.name + "' of " + owner +
                                            ": constant takes 1 parameter, got " + std::to_string(mf.params.size()));
        term.value = mf.params[0];
        if (any_linear) term.coefficients.assign(spec.inputs.size(), 0.0);
      } else if (mf.type == "linear") {
        if (mf.params.size() != spec.inputs.size() + 1)
          cursor_.fail(mf.params_token, mf.key.text + " '" + mf.name + "' of " + owner + ": linear takes " +
                                            std::to_string(spec.inputs.size() + 1) +
                                            " parameters (one per input, then the constant), got " +
                                            std::to_string(mf.params.size()));
        term.coefficients.assign(mf.params.begin(), mf.params.end() - 1);
        term.value = mf.params.back();
      } else {
        cursor_.fail(mf.type_token, mf.key.text + " '" + mf.name + "' of " + owner + ": output function '" + mf.type +
                                        "' is not supported in a Sugeno system; expected constant or linear");
      }
      for (const OutputTerm& earlier : output.terms)
        if (earlier.name == term.name)
          cursor_.fail(mf.name_token, mf.key.text + " '" + mf.name + "' of " + owner + " is '" + term.name +
                                          "' as a flcgen name, as is an earlier term's; expected distinct names");
      output.terms.push_back(term);
    }
    read_methods(spec, mamdani);
    read_rules(spec);
    check_sugeno_aggregation(spec, mamdani);
    return spec;
  }

  void read_methods(Spec& spec, bool mamdani) {
    Inference& inference = spec.inference;
    const TextValue& and_method = method("AndMethod", "min");
    if (and_method.text == "min") inference.and_operator = AndOperator::kMin;
    else if (and_method.text == "prod") inference.and_operator = AndOperator::kProduct;
    else bad_choice(and_method, "AndMethod", "min, prod");
    const TextValue& or_method = method("OrMethod", "max");
    if (or_method.text == "max") inference.or_operator = OrOperator::kMax;
    else if (or_method.text == "probor") inference.or_operator = OrOperator::kProbabilistic;
    else bad_choice(or_method, "OrMethod", "max, probor");
    const TextValue& imp = method("ImpMethod", mamdani ? "min" : "prod");
    if (imp.text != "min" && imp.text != "prod") bad_choice(imp, "ImpMethod", "min, prod");
    const TextValue& agg = method("AggMethod", mamdani ? "max" : "sum");
    if (agg.text != "max" && agg.text != "sum") bad_choice(agg, "AggMethod", "max, sum");
    const TextValue& defuzz = method("DefuzzMethod", mamdani ? "centroid" : "wtaver");
    if (mamdani) {
      inference.implication = imp.text == "min" ? Implication::kMin : Implication::kProduct;
      inference.aggregation = agg.text == "max" ? Aggregation::kMax : Aggregation::kSum;
      static const std::pair<const char*, Defuzzifier> kMethods[] = {
          {"centroid", Defuzzifier::kCentroid},        {"bisector", Defuzzifier::kBisector},
          {"mom", Defuzzifier::kMeanOfMaximum},        {"som", Defuzzifier::kSmallestOfMaximum},
          {"lom", Defuzzifier::kLargestOfMaximum}};
      bool found = false;
      for (const auto& [name, defuzzifier] : kMethods)
        if (defuzz.text == name) {
          inference.defuzzifier = defuzzifier;
          found = true;
        }
      if (!found) bad_choice(defuzz, "DefuzzMethod", "centroid, bisector, mom, som, lom", " (Type='mamdani')");
      // evalfis samples the output range at 101 points, both ends included.
      inference.resolution = 101;
      inference.sampling = Inference::Sampling::kEndpoints;
    } else {
      if (defuzz.text == "wtaver") inference.defuzzifier = Defuzzifier::kWeightedAverage;
      else if (defuzz.text == "wtsum") inference.defuzzifier = Defuzzifier::kWeightedSum;
      else bad_choice(defuzz, "DefuzzMethod", "wtaver, wtsum", " (Type='sugeno')");
      sugeno_aggregation_ = agg;
    }
  }

  // A Sugeno AggMethod='max' merges, by max, the rules whose outputs are equal (Octave compares
  // the values); flcgen sums every rule, which is the same when no two rules share a value.
  void check_sugeno_aggregation(const Spec& spec, bool mamdani) {
    if (mamdani || sugeno_aggregation_.text != "max") return;
    // Linear outputs: equal values on a measure-zero set only, unless two rules share a term.
    bool distinct = spec.output.kind == OutputKind::kConstant || consequents_unique(spec);
    for (size_t r = 0; distinct && spec.output.kind == OutputKind::kConstant && r < spec.rules.size(); ++r)
      for (size_t s = 0; s < r; ++s)
        if (spec.output.terms[static_cast<size_t>(spec.rules[r].consequent)].value ==
            spec.output.terms[static_cast<size_t>(spec.rules[s].consequent)].value)
          distinct = false;
    if (!distinct)
      cursor_.fail(sugeno_aggregation_.token,
                   "AggMethod='max' in a Sugeno system merges rules with the same output by max, and flcgen sums "
                   "every rule's weight; expected 'sum'");
  }

  int term_index(const NumberValue& value, size_t term_count, const std::string& what, bool allow_zero) {
    const Token& token = value.token;
    if (value.value < 0)
      cursor_.fail(token, what + " " + token.text + ": negation (NOT) is not supported; expected a term index from " +
                              (allow_zero ? "0" : "1") + " to " + std::to_string(term_count));
    if (value.value != std::floor(value.value))
      cursor_.fail(token, what + " " + token.text +
                              ": a fractional index is a hedge (very, somewhat, ...) to the fuzzy-logic toolkit; "
                              "hedges are not supported; expected a whole term index");
    if (value.value > static_cast<double>(term_count) || (!allow_zero && value.value == 0))
      cursor_.fail(token, what + " " + token.text + " is out of range; expected a term index from " +
                              (allow_zero ? "0" : "1") + " to " + std::to_string(term_count));
    return static_cast<int>(value.value) - 1;
  }

  void read_rules(Spec& spec) {
    if (!rules_seen_) cursor_.fail(cursor_.peek(), "missing [Rules] section");
    for (const RuleDraft& draft : rules_) {
      Rule rule;
      rule.where = cursor_.where(draft.first);
      if (draft.antecedent.size() != spec.inputs.size())
        cursor_.fail(draft.first, "rule has " + std::to_string(draft.antecedent.size()) + " antecedent indices; expected " +
                                      std::to_string(spec.inputs.size()) + ", one per input");
      bool tests_any = false;
      for (size_t i = 0; i < spec.inputs.size(); ++i) {
        const int term = term_index(draft.antecedent[i], spec.inputs[i].terms.size(),
                                    "antecedent of input '" + spec.inputs[i].name + "'", true);
        rule.antecedent.push_back(term < 0 ? Rule::kAnyTerm : term);
        tests_any = tests_any || term >= 0;
      }
      if (!tests_any) cursor_.fail(draft.first, "rule tests no input (every antecedent index is 0); expected at least one test");
      if (draft.consequent.size() != 1)
        cursor_.fail(draft.first, "rule has " + std::to_string(draft.consequent.size()) +
                                      " consequent indices; expected 1, for the one output");
      rule.consequent = term_index(draft.consequent[0], spec.output.terms.size(),
                                   "consequent of output '" + spec.output.name + "'", false);
      if (draft.weight.value != 1.0)
        cursor_.fail(draft.weight.token, "rule weight " + draft.weight.token.text + " is not supported; expected 1");
      if (draft.connection.value == 1.0) rule.connective = Connective::kAnd;
      else if (draft.connection.value == 2.0) rule.connective = Connective::kOr;
      else cursor_.fail(draft.connection.token, "rule connection " + draft.connection.token.text +
                                                    " is not supported; expected 1 (AND) or 2 (OR)");
      spec.rules.push_back(rule);
    }
    if (spec.rules.empty()) cursor_.fail(rules_token_, "[Rules]: expected at least one rule");
    if (counts_.count("NumRules") && static_cast<size_t>(counts_["NumRules"].value) != spec.rules.size())
      cursor_.fail(counts_["NumRules"].token, "NumRules=" + counts_["NumRules"].token.text + " but [Rules] has " +
                                                  std::to_string(spec.rules.size()) + " rules; expected NumRules=" +
                                                  std::to_string(spec.rules.size()));
  }

  TokenCursor cursor_;
  bool system_seen_ = false, rules_seen_ = false;
  Token rules_token_;
  std::optional<TextValue> system_name_;
  std::map<std::string, TextValue> methods_;
  std::map<std::string, NumberValue> counts_;
  std::map<int, VariableDraft> inputs_, outputs_;
  std::vector<RuleDraft> rules_;
  TextValue sugeno_aggregation_;
};

}  // namespace

Spec read_fis(const std::string& text, const std::string& path) { return FisReader(text, path).read(); }

}  // namespace flcgen::interop::detail
