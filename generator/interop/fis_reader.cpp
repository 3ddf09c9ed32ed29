// MATLAB / Octave .fis: [System], [Input<k>], [Output<k>] and [Rules] sections of `Key=value`
// lines, read with MATLAB's semantics (docs/spec.md#semantics), and the keys, types and
// membership functions fuzzylite writes in its .fis dialect (Enabled, Default, LockPrevious,
// LockRange; Type hybrid and tsukamoto; rampmf, concavemf, discretemf, function, ...). Rules refer
// to terms by index, so names are only labels: each becomes a distinct flcgen identifier, the
// original kept as the label. docs/interop.md has the mapping.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "fuzzy/membership.hpp"
#include "interop/interop_detail.hpp"

namespace flcgen::interop::detail {
namespace {

// A MATLAB membership function: its name, our shape, and for each of our parameters (in
// Term::points order) the index of the MATLAB parameter that holds it.
struct FisShape {
  const char* mf;
  Shape shape;
  int count;
  std::array<int, 4> order;
};
constexpr FisShape kFisShapes[] = {
    {"trimf", Shape::kTriangle, 3, {0, 1, 2, 0}},           {"trapmf", Shape::kTrapezoid, 4, {0, 1, 2, 3}},
    {"gaussmf", Shape::kGaussian, 2, {1, 0, 0, 0}},         {"gauss2mf", Shape::kGaussian2, 4, {1, 0, 3, 2}},
    {"gbellmf", Shape::kBell, 3, {2, 0, 1, 0}},             {"sigmf", Shape::kSigmoid, 2, {1, 0, 0, 0}},
    {"dsigmf", Shape::kSigmoidDifference, 4, {1, 0, 2, 3}}, {"psigmf", Shape::kSigmoidProduct, 4, {1, 0, 2, 3}},
    {"zmf", Shape::kZShape, 2, {0, 1, 0, 0}},               {"smf", Shape::kSShape, 2, {0, 1, 0, 0}},
    {"pimf", Shape::kPiShape, 4, {0, 1, 2, 3}},             {"linzmf", Shape::kLeftShoulder, 2, {0, 1, 0, 0}},
    {"linsmf", Shape::kRightShoulder, 2, {0, 1, 0, 0}},
    // fuzzylite's .fis names for its own terms, in its parameter order.
    {"concavemf", Shape::kConcave, 2, {0, 1, 0, 0}},        {"cosinemf", Shape::kCosine, 2, {0, 1, 0, 0}},
    {"spikemf", Shape::kSpike, 2, {0, 1, 0, 0}},            {"binarymf", Shape::kBinary, 2, {0, 1, 0, 0}},
};
constexpr const char* kMfNames =
    "trimf, trapmf, gaussmf, gauss2mf, gbellmf, sigmf, dsigmf, psigmf, zmf, smf, pimf, linsmf, linzmf, and "
    "fuzzylite's rampmf, rectmf, concavemf, cosinemf, spikemf, binarymf, discretemf, constant, linear, function";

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
  std::string raw;  // a function's formula
};
struct VariableDraft {
  Token header;
  std::optional<TextValue> name;
  std::optional<NumberValue> range_min;  // token: the '[' of the range
  double range_max = 0.0;
  std::optional<NumberValue> num_mfs;
  std::map<int, MfDraft> mfs;
  std::optional<NumberValue> enabled, default_value, lock_previous, lock_range;
};
struct RuleDraft {
  Token first;
  std::vector<NumberValue> antecedent, consequent;
  NumberValue weight, connection;
};

class FisReader {
 public:
  FisReader(const std::string& text, const std::string& path)
      : lines_(split_lines(text)), cursor_(tokenize(text, path, {"%#", false, false, true, true}), path) {}

  Spec read() {
    parse();
    return build();
  }

 private:
  static std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  }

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

  // The k of "Input<k>", "MF<k>" (1 to 100000), or 0 when the text is not of that form.
  static int numbered(const std::string& text, const std::string& prefix) {
    if (text.rfind(prefix, 0) != 0 || text.size() == prefix.size() || text.size() > prefix.size() + 7) return 0;
    const std::string digits = text.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits[0] == '0') return 0;
    const int k = std::stoi(digits);
    return k <= 1000000 ? k : 0;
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
          const int index = checked_index(digits, token, "section [" + section + "]");
          auto& variables = prefix == "Input" ? inputs_ : outputs_;
          if (variables.count(index)) duplicate();
          variables[index].header = token;
          return;
        }
      }
    }
    cursor_.fail(token, "unknown section [" + section + "]; expected System, Input<k>, Output<k> or Rules");
  }

  // A section's or MF's index (digits only, checked by the caller): at most 1000000, as every
  // count of the file; std::stoi's own out_of_range said only "stoi".
  int checked_index(const std::string& digits, const Token& token, const std::string& what) {
    if (digits.size() > 7 || std::stol(digits) > 1'000'000)
      cursor_.fail(token, what + ": index " + digits + " is too large; expected at most 1000000");
    return std::stoi(digits);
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

  // fuzzylite's 'function',[formula]: the text between the brackets, as written.
  std::string raw_brackets(Token* open) {
    *open = cursor_.peek();
    cursor_.expect_symbol("[");
    const std::string& line = lines_[static_cast<size_t>(open->line - 1)];
    const size_t start = static_cast<size_t>(open->column);  // just after '['
    const size_t close = line.rfind(']');
    if (close == std::string::npos || close < start) cursor_.fail(*open, "function: expected its formula in [...]");
    while (!cursor_.peek().at_line_end()) cursor_.next();
    return line.substr(start, close - start);
  }

  void parse_entry(const std::string& section) {
    const Token key = cursor_.expect_word("a key (Name=..., ...)");
    cursor_.expect_symbol("=");
    const auto seen = [&](bool already) {
      if (already) cursor_.fail(key, "duplicate key '" + key.text + "' in [" + section + "]");
    };
    const std::string& k = key.text;
    if (section == "System") {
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
      VariableDraft& variable = (input ? inputs_ : outputs_)[numbered(section, input ? "Input" : "Output")];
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
      } else if (k == "Enabled" || (!input && (k == "Default" || k == "LockPrevious" || k == "LockRange"))) {
        // fuzzylite's keys
        std::optional<NumberValue>& slot = k == "Enabled"       ? variable.enabled
                                           : k == "Default"     ? variable.default_value
                                           : k == "LockPrevious" ? variable.lock_previous
                                                                 : variable.lock_range;
        seen(slot.has_value());
        const Token token = cursor_.peek();
        double value = 0.0;
        if (token.kind == Token::Kind::kWord && parse_fuzzylite_number(token.text, &value)) {
          cursor_.next();
          slot = NumberValue{token, value};
        } else {
          slot = number_value(k);
        }
      } else if (k.rfind("MF", 0) == 0 && k.size() > 2 && k.find_first_not_of("0123456789", 2) == std::string::npos &&
                 k[2] != '0') {
        const int index = checked_index(k.substr(2), key, k);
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
        if (mf.type == "function")
          mf.raw = raw_brackets(&mf.params_token);
        else
          mf.params = number_list(k, &mf.params_token);
        variable.mfs[index] = mf;
      } else {
        cursor_.fail(key, "unknown key '" + k + "' in [" + section + "]; expected one of Name, Range, NumMFs, MF<k>" +
                              (input ? ", Enabled" : ", Enabled, Default, LockPrevious, LockRange"));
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

  void check_count(const MfDraft& mf, const std::string& owner, size_t count, bool height) {
    if (mf.params.size() == count || (height && mf.params.size() == count + 1)) return;
    cursor_.fail(mf.params_token, mf.key.text + " '" + mf.name + "' of " + owner + ": " + mf.type + " takes " +
                                      std::to_string(count) + " parameters" + (height ? " (and an optional height)" : "") +
                                      ", got " + std::to_string(mf.params.size()));
  }

  double height_of(const MfDraft& mf, const std::string& owner, size_t count) {
    if (mf.params.size() <= count) return 1.0;
    const double height = mf.params[count];
    if (!(height >= 0.0 && height <= 1.0))
      cursor_.fail(mf.params_token, mf.key.text + " '" + mf.name + "' of " + owner + ": height " + number_text(height) +
                                        " is outside [0, 1]");
    return height;
  }

  Term read_mf(const MfDraft& mf, const std::string& owner, NameScope& names) {
    Term term;
    names.take(mf.name, term.name, term.label);
    term.where = cursor_.where(mf.name_token);
    const auto& p = mf.params;
    if (mf.type == "rampmf" || mf.type == "rectmf") {
      check_count(mf, owner, 2, true);
      term.height = height_of(mf, owner, 2);
      if (mf.type == "rectmf") {
        term.shape = Shape::kTrapezoid;
        term.points = {p[0], p[0], p[1], p[1]};
        return term;
      }
      if (p[0] == p[1])
        cursor_.fail(mf.params_token, mf.key.text + " '" + mf.name + "' of " + owner +
                                          ": a rampmf with equal start and end is 0 everywhere; expected start != end");
      term.shape = p[0] < p[1] ? Shape::kRightShoulder : Shape::kLeftShoulder;
      term.points = p[0] < p[1] ? std::array<double, 4>{p[0], p[1], 0, 0} : std::array<double, 4>{p[1], p[0], 0, 0};
      return term;
    }
    if (mf.type == "discretemf") {
      if (p.size() < 4)
        cursor_.fail(mf.params_token, mf.key.text + " '" + mf.name + "' of " + owner + ": discretemf takes x y pairs");
      term.shape = Shape::kDiscrete;
      if (p.size() % 2 == 1) term.height = height_of(mf, owner, p.size() - 1);
      for (size_t k = 0; k + 1 < p.size(); k += 2) {
        if (!term.xy.empty() && !(p[k] > term.xy.back().first))
          cursor_.fail(mf.params_token, mf.key.text + " '" + mf.name + "' of " + owner + ": discretemf x values must increase");
        term.xy.push_back({p[k], p[k + 1]});
      }
      return term;
    }
    if (mf.type == "function") {
      term.shape = Shape::kFunction;
      term.function.text = mf.raw;
      term.function.where = cursor_.where(mf.params_token);
      term.function.where.column += 1;
      return term;
    }
    if (mf.type == "constant") {  // a constant degree as a fuzzy set (fuzzylite)
      check_count(mf, owner, 1, false);
      term.shape = Shape::kConstant;
      term.points = {p[0], 0, 0, 0};
      return term;
    }
    for (const FisShape& shape : kFisShapes) {
      if (mf.type != shape.mf) continue;
      term.shape = shape.shape;
      check_count(mf, owner, static_cast<size_t>(shape.count), true);
      term.height = height_of(mf, owner, static_cast<size_t>(shape.count));
      for (int k = 0; k < shape.count; ++k)
        term.points[static_cast<size_t>(k)] = p[static_cast<size_t>(shape.order[static_cast<size_t>(k)])];
      return term;
    }
    cursor_.fail(mf.type_token, mf.key.text + " '" + mf.name + "' of " + owner + ": membership function '" + mf.type +
                                    "' is not supported; expected one of " + kMfNames);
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
    // fuzzylite reads the MF lines and not the count; so does flcgen, and says so.
    if (variable.num_mfs && static_cast<int>(variable.num_mfs->value) != static_cast<int>(mfs.size()))
      notes_.push_back({cursor_.where(variable.num_mfs->token), owner + ": NumMFs=" + variable.num_mfs->token.text +
                                                                    " but " + std::to_string(mfs.size()) +
                                                                    " MF lines follow; the " +
                                                                    std::to_string(mfs.size()) + " lines are read"});
    if (mfs.empty()) cursor_.fail(variable.header, owner + ": expected at least one MF<k> line");
    return mfs;
  }

  void variable_basics(const VariableDraft& variable, std::string* name, std::string* label, double* lo, double* hi) {
    if (!variable.name) cursor_.fail(variable.header, std::string("[") + variable.header.text + "]: missing Name");
    if (!variable.range_min) cursor_.fail(variable.header, std::string("[") + variable.header.text + "]: missing Range");
    names_.take(variable.name->text, *name, *label);
    *lo = variable.range_min->value;
    *hi = variable.range_max;
  }

  template <typename Map>
  void check_sequence(const Map& variables, const char* kind) {
    int expected = 1;
    for (const auto& [index, variable] : variables) {
      if (index != expected)
        cursor_.fail(variable.header, "[" + variable.header.text + "] follows [" + kind + std::to_string(expected - 1) +
                                          "]; expected [" + kind + std::to_string(expected) + "]");
      ++expected;
    }
  }

  Spec build() {
    Spec spec;
    spec.source_path = cursor_.path();
    spec.semantics = Semantics::kMatlab;
    NameScope system;
    system.take(system_name_ ? system_name_->text : file_stem(cursor_.path()), spec.name, spec.label);
    if (!methods_.count("Type")) cursor_.fail(cursor_.peek(), "[System]: missing Type; expected 'mamdani' or 'sugeno'");
    const TextValue& type = methods_["Type"];
    if (type.text != "mamdani" && type.text != "sugeno" && type.text != "hybrid" && type.text != "tsukamoto")
      bad_choice(type, "Type", "mamdani, sugeno (and fuzzylite's hybrid, tsukamoto)");

    check_sequence(inputs_, "Input");
    check_sequence(outputs_, "Output");
    if (inputs_.empty()) cursor_.fail(cursor_.peek(), "missing [Input1] section; expected at least one input");
    if (outputs_.empty()) cursor_.fail(cursor_.peek(), "missing [Output1] section; expected at least one output");
    for (const char* count : {"NumInputs", "NumOutputs"}) {
      const size_t have = std::string(count) == "NumInputs" ? inputs_.size() : outputs_.size();
      if (counts_.count(count) && static_cast<size_t>(counts_[count].value) != have)
        notes_.push_back({cursor_.where(counts_[count].token),
                          std::string(count) + "=" + counts_[count].token.text + " but the file has " + std::to_string(have) +
                              (std::string(count) == "NumInputs" ? " [Input<k>]" : " [Output<k>]") +
                              " sections; the sections are read"});
    }

    for (const auto& [index, draft] : inputs_) {
      InputVariable input;
      input.where = cursor_.where(draft.header);
      input.lock_range = false;  // evalfis evaluates an input outside its range as it is
      variable_basics(draft, &input.name, &input.label, &input.min, &input.max);
      if (draft.enabled) input.enabled = draft.enabled->value == 1.0;
      NameScope terms;
      for (const MfDraft& mf : ordered_mfs(draft, "input '" + input.name + "'"))
        input.terms.push_back(read_mf(mf, "input '" + input.name + "'", terms));
      spec.inputs.push_back(input);
    }
    for (const auto& [index, draft] : outputs_) spec.outputs.push_back(read_output(spec, draft, type.text));
    // MATLAB has no Tsukamoto outputs: a .fis with them is fuzzylite's own, read with fuzzylite's
    // semantics (its tolerance, NaN when no rule fires unless the file says otherwise).
    if (std::any_of(spec.outputs.begin(), spec.outputs.end(), [](const OutputVariable& o) { return o.kind == OutputKind::kTsukamoto; })) {
      spec.semantics = Semantics::kFuzzylite;
      spec.tolerance = 1e-6;
      size_t o = 0;
      for (const auto& [index, draft] : outputs_) {
        if (!draft.default_value) spec.outputs[o].default_value = std::nan("");
        ++o;
      }
    }
    read_methods(spec);
    read_rules(spec);
    return spec;
  }

  OutputVariable read_output(const Spec& spec, const VariableDraft& draft, const std::string& system_type) {
    OutputVariable output;
    output.where = cursor_.where(draft.header);
    variable_basics(draft, &output.name, &output.label, &output.min, &output.max);
    // MATLAB's evalfis answers the middle of the output range when no rule fires (fuzzylite's
    // Default key, where the file has one, says otherwise).
    output.default_value = 0.5 * (output.min + output.max);
    if (draft.default_value) output.default_value = draft.default_value->value;
    if (draft.lock_previous) output.lock_previous = draft.lock_previous->value == 1.0;
    if (draft.lock_range) output.lock_range = draft.lock_range->value == 1.0;
    if (draft.enabled) output.enabled = draft.enabled->value == 1.0;
    const std::string owner = "output '" + output.name + "'";
    const std::vector<MfDraft> mfs = ordered_mfs(draft, owner);
    bool functions = false, sets = false;
    for (const MfDraft& mf : mfs) {
      const bool sugeno_term = mf.type == "constant" || mf.type == "linear" || mf.type == "function";
      functions = functions || sugeno_term;
      sets = sets || !sugeno_term;
    }
    // Each output's kind: Mamdani in a mamdani system, Sugeno in a sugeno one; a hybrid system
    // (fuzzylite) mixes them by their terms; a tsukamoto one has sets read back at the degree, and
    // so does a sugeno system with sets (fuzzylite 5 wrote its Tsukamoto systems so).
    if (system_type == "mamdani" || (system_type == "hybrid" && sets)) output.kind = OutputKind::kMamdani;
    else if ((system_type == "tsukamoto" || system_type == "sugeno") && sets) output.kind = OutputKind::kTsukamoto;
    else output.kind = OutputKind::kSugeno;
    if (output.kind != OutputKind::kSugeno && !sets)
      cursor_.fail(draft.header, owner + ": a " + system_type + " system's output needs membership functions");
    if (output.kind == OutputKind::kSugeno && sets)
      for (const MfDraft& mf : mfs)
        if (mf.type != "constant" && mf.type != "linear" && mf.type != "function")
          cursor_.fail(mf.type_token, mf.key.text + " '" + mf.name + "' of " + owner + ": a membership function in a "
                                          "Sugeno output; expected constant or linear (Type='" + system_type + "')");
    NameScope terms;
    for (const MfDraft& mf : mfs) {
      OutputTerm term;
      terms.take(mf.name, term.name, term.label);
      term.where = cursor_.where(mf.name_token);
      if (output.kind != OutputKind::kSugeno) {
        term.form = OutputTerm::Form::kSet;
        NameScope one;
        term.set = read_mf(mf, owner, one);
        term.set.name = term.name;
        term.set.label = term.label;
      } else if (mf.type == "constant") {
        check_count(mf, owner, 1, false);
        term.form = OutputTerm::Form::kConstant;
        term.value = mf.params[0];
      } else if (mf.type == "linear") {
        term.form = OutputTerm::Form::kLinear;
        if (mf.params.size() != spec.inputs.size() + 1)
          cursor_.fail(mf.params_token, mf.key.text + " '" + mf.name + "' of " + owner + ": linear takes " +
                                            std::to_string(spec.inputs.size() + 1) +
                                            " parameters (one per input, then the constant), got " +
                                            std::to_string(mf.params.size()));
        term.coefficients.assign(mf.params.begin(), mf.params.end() - 1);
        term.value = mf.params.back();
      } else {
        term.form = OutputTerm::Form::kFunction;
        term.function.text = mf.raw;
        term.function.where = cursor_.where(mf.params_token);
        term.function.where.column += 1;
      }
      output.terms.push_back(term);
    }
    return output;
  }

  std::optional<TNorm> tnorm_method(const TextValue& value, const std::string& key) {
    static const std::pair<const char*, TNorm> kNames[] = {
        {"min", TNorm::kMinimum},
        {"prod", TNorm::kProduct},
        {"bounded_difference", TNorm::kBoundedDifference},
        {"drastic_product", TNorm::kDrasticProduct},
        {"einstein_product", TNorm::kEinsteinProduct},
        {"hamacher_product", TNorm::kHamacherProduct},
        {"nilpotent_minimum", TNorm::kNilpotentMinimum}};
    if (value.text.empty()) return std::nullopt;
    for (const auto& [name, op] : kNames)
      if (value.text == name) return op;
    bad_choice(value, key, "min, prod, and fuzzylite's bounded_difference, drastic_product, einstein_product, "
                           "hamacher_product, nilpotent_minimum");
  }

  std::optional<SNorm> snorm_method(const TextValue& value, const std::string& key) {
    static const std::pair<const char*, SNorm> kNames[] = {
        {"max", SNorm::kMaximum},
        {"probor", SNorm::kProbabilisticSum},
        {"sum", SNorm::kUnboundedSum},
        {"bounded_sum", SNorm::kBoundedSum},
        {"normalized_sum", SNorm::kNormalizedSum},
        {"drastic_sum", SNorm::kDrasticSum},
        {"einstein_sum", SNorm::kEinsteinSum},
        {"hamacher_sum", SNorm::kHamacherSum},
        {"nilpotent_maximum", SNorm::kNilpotentMaximum}};
    if (value.text.empty()) return std::nullopt;
    for (const auto& [name, op] : kNames)
      if (value.text == name) return op;
    bad_choice(value, key, "max, probor, sum, and fuzzylite's bounded_sum, normalized_sum, drastic_sum, einstein_sum, "
                           "hamacher_sum, nilpotent_maximum");
  }

  void read_methods(Spec& spec) {
    RuleBlock block;
    const bool any_mamdani = std::any_of(spec.outputs.begin(), spec.outputs.end(),
                                         [](const OutputVariable& o) { return o.kind == OutputKind::kMamdani; });
    const std::optional<TNorm> conjunction = tnorm_method(method("AndMethod", "min"), "AndMethod");
    const std::optional<SNorm> disjunction = snorm_method(method("OrMethod", "max"), "OrMethod");
    const std::optional<TNorm> implication = tnorm_method(method("ImpMethod", any_mamdani ? "min" : "prod"), "ImpMethod");
    const std::optional<SNorm> aggregation = snorm_method(method("AggMethod", any_mamdani ? "max" : "sum"), "AggMethod");
    if (conjunction) block.conjunction = *conjunction;
    if (disjunction) block.disjunction = *disjunction;
    if (implication) block.implication = *implication;
    uses_and_needs_ = !conjunction;
    uses_or_needs_ = !disjunction;
    if (any_mamdani && !implication)
      cursor_.fail(methods_["ImpMethod"].token, "ImpMethod='': a Mamdani output needs an implication; expected min or prod");
    spec.blocks.push_back(block);

    const TextValue& defuzz = method("DefuzzMethod", any_mamdani ? "centroid" : "wtaver");
    static const std::pair<const char*, Defuzzifier> kMethods[] = {
        {"centroid", Defuzzifier::kCentroid},     {"bisector", Defuzzifier::kBisector},
        {"mom", Defuzzifier::kMeanOfMaximum},     {"som", Defuzzifier::kSmallestOfMaximum},
        {"lom", Defuzzifier::kLargestOfMaximum},  {"wtaver", Defuzzifier::kWeightedAverage},
        {"wtsum", Defuzzifier::kWeightedSum}};
    std::optional<Defuzzifier> defuzzifier;
    for (const auto& [name, d] : kMethods)
      if (defuzz.text == name) defuzzifier = d;
    if (!defuzzifier) bad_choice(defuzz, "DefuzzMethod", "centroid, bisector, mom, som, lom, wtaver, wtsum");
    for (OutputVariable& output : spec.outputs) {
      const bool mamdani = output.kind == OutputKind::kMamdani;
      // One DefuzzMethod for the system: the Mamdani outputs take it; a Sugeno output of a
      // hybrid system is a weighted average, as every Sugeno output in MATLAB.
      if (mamdani) {
        if (defuzzifier_is_weighted(*defuzzifier))
          bad_choice(defuzz, "DefuzzMethod", "centroid, bisector, mom, som, lom", " (a Mamdani output)");
        output.defuzzifier = *defuzzifier;
        // evalfis samples the output range at 101 points, both ends included.
        output.resolution = 101;
        output.sampling = Sampling::kEndpoints;
        if (!aggregation)
          cursor_.fail(methods_["AggMethod"].token, "AggMethod='': a Mamdani output needs an aggregation; expected max, sum or probor");
        output.aggregation = aggregation;
      } else {
        output.defuzzifier = defuzzifier_is_weighted(*defuzzifier) ? *defuzzifier : Defuzzifier::kWeightedAverage;
        // MATLAB ignores AggMethod in a Sugeno system; it is kept so an export writes it back
        // (a sum is what no aggregation does: the rules' degrees add up).
        output.aggregation = aggregation == SNorm::kUnboundedSum ? std::nullopt : aggregation;
      }
    }
  }

  // MATLAB's index of a term, with fuzzylite's and Octave's hedges in the fraction (.01 seldom,
  // .05 somewhat, .2 very, .3 extremely, .4 very very, .99 any) and NOT in the sign.
  struct IndexedTerm {
    int term = Rule::kAnyTerm;  // 0-based; kAnyTerm for 0
    bool negated = false;
    std::vector<Hedge> hedges;
    bool any = false;
  };

  IndexedTerm indexed(const NumberValue& value, size_t term_count, const std::string& what) {
    const Token& token = value.token;
    IndexedTerm result;
    const double magnitude = std::abs(value.value);
    result.negated = value.value < 0;
    const double whole = std::floor(magnitude);
    const double fraction = std::round((magnitude - whole) * 100.0) / 100.0;
    if (fraction == 0.01) result.hedges = {Hedge::kSeldom};
    else if (fraction == 0.05) result.hedges = {Hedge::kSomewhat};
    else if (fraction == 0.2) result.hedges = {Hedge::kVery};
    else if (fraction == 0.3) result.hedges = {Hedge::kExtremely};
    else if (fraction == 0.4) result.hedges = {Hedge::kVery, Hedge::kVery};
    else if (fraction == 0.99) result.any = true;
    else if (fraction != 0.0)
      cursor_.fail(token, what + " " + token.text + ": the fraction ." + std::to_string(static_cast<int>(fraction * 100)) +
                              " is no hedge; expected .01 (seldom), .05 (somewhat), .2 (very), .3 (extremely), "
                              ".4 (very very) or .99 (any)");
    if (whole > static_cast<double>(term_count))
      cursor_.fail(token, what + " " + token.text + " is out of range; expected a term index from 0 to " +
                              std::to_string(term_count));
    result.term = whole == 0 ? Rule::kAnyTerm : static_cast<int>(whole) - 1;
    return result;
  }

  void read_rules(Spec& spec) {
    if (!rules_seen_) cursor_.fail(cursor_.peek(), "missing [Rules] section");
    for (const RuleDraft& draft : rules_) {
      Rule rule;
      rule.where = cursor_.where(draft.first);
      if (draft.antecedent.size() != spec.inputs.size())
        cursor_.fail(draft.first, "rule has " + std::to_string(draft.antecedent.size()) + " antecedent indices; expected " +
                                      std::to_string(spec.inputs.size()) + ", one per input");
      if (draft.consequent.size() != spec.outputs.size())
        cursor_.fail(draft.first, "rule has " + std::to_string(draft.consequent.size()) +
                                      " consequent indices; expected " + std::to_string(spec.outputs.size()) +
                                      ", one per output");
      Antecedent::Step::Kind joint = Antecedent::Step::Kind::kAnd;
      if (draft.connection.value == 2.0) joint = Antecedent::Step::Kind::kOr;
      else if (draft.connection.value != 1.0)
        cursor_.fail(draft.connection.token, "rule connection " + draft.connection.token.text +
                                                 " is not supported; expected 1 (AND) or 2 (OR)");
      for (size_t i = 0; i < spec.inputs.size(); ++i) {
        const IndexedTerm t = indexed(draft.antecedent[i], spec.inputs[i].terms.size(),
                                      "antecedent of input '" + spec.inputs[i].name + "'");
        // Index 0 tests nothing; 0.99 is fuzzylite's `any`, true whatever the input (fuzzy/norms.hpp).
        if (t.term == Rule::kAnyTerm && !t.any) continue;
        if (!t.hedges.empty()) note_hedge(spec, draft.antecedent[i].token);
        Proposition p;
        p.variable = static_cast<int>(i);
        p.term = t.term == Rule::kAnyTerm ? 0 : t.term;
        p.where = cursor_.where(draft.antecedent[i].token);
        if (t.negated) p.hedges.push_back(Hedge::kNot);
        p.hedges.insert(p.hedges.end(), t.hedges.begin(), t.hedges.end());
        if (t.any) p.hedges.push_back(Hedge::kAny);
        rule.antecedent.steps.push_back({Antecedent::Step::Kind::kProposition, static_cast<int>(rule.antecedent.propositions.size())});
        if (!rule.antecedent.propositions.empty()) {
          rule.antecedent.steps.push_back({joint, 0});
          if (joint == Antecedent::Step::Kind::kAnd && uses_and_needs_)
            cursor_.fail(draft.first, "rule joins its tests by AND and AndMethod is ''; expected an AndMethod");
          if (joint == Antecedent::Step::Kind::kOr && uses_or_needs_)
            cursor_.fail(draft.first, "rule joins its tests by OR and OrMethod is ''; expected an OrMethod");
        }
        rule.antecedent.propositions.push_back(p);
      }
      if (rule.antecedent.propositions.empty()) {
        // fuzzylite writes a rule it cannot say in .fis (one that tests an output) with no tests,
        // and reading it back loads no rule: it never fires, so it is left out.
        spec.import_notes.push_back({rule.where, "rule tests no input (every antecedent index is 0): it never fires, "
                                                 "as fuzzylite reads it, and is left out"});
        continue;
      }
      for (size_t o = 0; o < spec.outputs.size(); ++o) {
        const OutputVariable& output = spec.outputs[o];
        const IndexedTerm t = indexed(draft.consequent[o], output.terms.size(), "consequent of output '" + output.name + "'");
        if (t.term == Rule::kAnyTerm) {
          if (t.any) cursor_.fail(draft.consequent[o].token, "consequent " + draft.consequent[o].token.text +
                                                                  ": 'any' tests nothing and cannot conclude");
          continue;
        }
        Conclusion c;
        c.output = static_cast<int>(o);
        c.term = t.term;
        c.where = cursor_.where(draft.consequent[o].token);
        c.hedges = t.hedges;
        if (!t.hedges.empty()) note_hedge(spec, draft.consequent[o].token);
        // MATLAB's NOT of a Mamdani consequent is the complement of the set; of a Sugeno one, 1 - the
        // rule's degree (as fuzzylite's not).
        if (t.negated) {
          if (output.kind == OutputKind::kMamdani) c.complement = true;
          else c.hedges.insert(c.hedges.begin(), Hedge::kNot);
        }
        rule.conclusions.push_back(c);
      }
      if (rule.conclusions.empty())
        cursor_.fail(draft.first, "rule concludes on no output (every consequent index is 0)");
      rule.weight = draft.weight.value;
      if (!(rule.weight >= 0.0))
        cursor_.fail(draft.weight.token, "rule weight " + draft.weight.token.text + ": expected a number >= 0");
      spec.rules.push_back(rule);
    }
    if (spec.rules.empty()) cursor_.fail(rules_token_, "[Rules]: expected at least one rule");
    if (counts_.count("NumRules") && static_cast<size_t>(counts_["NumRules"].value) != rules_.size())
      notes_.push_back({cursor_.where(counts_["NumRules"].token),
                        "NumRules=" + counts_["NumRules"].token.text + " but [Rules] has " + std::to_string(rules_.size()) +
                            " rule lines; the lines are read"});
    spec.import_notes.insert(spec.import_notes.end(), notes_.begin(), notes_.end());
  }

  // Once a file: how a hedge in a term index reads (fuzzy/norms.hpp).
  void note_hedge(const Spec& spec, const Token& token) {
    if (hedge_noted_ || spec.semantics != Semantics::kMatlab) return;
    hedge_noted_ = true;
    notes_.push_back({cursor_.where(token),
                      "hedge " + token.text + ": MATLAB has no hedges; read as the Octave toolkit does, the degree "
                      "to the power 10 x the fraction (x^1/power for a Sugeno consequent); fuzzylite reads .01, .3, "
                      "as its seldom, extremely; .99 is fuzzylite's any under both readings"});
  }

  bool hedge_noted_ = false;
  std::vector<std::string> lines_;
  TokenCursor cursor_;
  bool system_seen_ = false, rules_seen_ = false;
  bool uses_and_needs_ = false, uses_or_needs_ = false;
  Token rules_token_;
  std::optional<TextValue> system_name_;
  std::map<std::string, TextValue> methods_;
  std::map<std::string, NumberValue> counts_;
  std::map<int, VariableDraft> inputs_, outputs_;
  std::vector<RuleDraft> rules_;
  NameScope names_;
  std::vector<std::pair<SourceLocation, std::string>> notes_;
};

}  // namespace

Spec read_fis(const std::string& text, const std::string& path) { return FisReader(text, path).read(); }

}  // namespace flcgen::interop::detail
