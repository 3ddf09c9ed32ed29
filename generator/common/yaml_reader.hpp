// Strict, located reading of YAML documents.
//
// yaml-cpp parses; this layer turns every way a document can be wrong into a SpecError that names
// the file, line and column, what is wrong and what was expected. A MapReader knows the keys its
// mapping may hold, so a misspelt key is an error rather than a silently ignored default.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "spec/source_location.hpp"

namespace flcgen {

// The largest magnitude of a range's ends (inputs and outputs). Within it, every product of two
// differences of ends (a grid step times a count, a squared distance in a Gaussian, a Mamdani
// moment summed over a million samples) stays finite in double arithmetic with room to spare;
// [-1e308, 1e308] made `eval` print NaN and infinities.
inline constexpr double kMaxRangeMagnitude = 1e150;

class YamlValue {
 public:
  YamlValue(YAML::Node node, std::string file, std::string context);

  // Parses a whole file; syntax errors become SpecErrors with the parser's position.
  static YamlValue load_file(const std::string& path);
  // The same for a document already in memory; `path` names it in messages.
  static YamlValue load_text(const std::string& text, const std::string& path);

  SourceLocation where() const;
  const std::string& context() const { return context_; }  // e.g. "input 'heading_error'.range"
  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  // The same node, named differently in messages (e.g. "input 'heading_error'").
  YamlValue renamed(std::string context) const { return YamlValue(node_, file_, std::move(context)); }

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }

  double as_number() const;       // a finite number
  // A number that may also be NaN (`nan`, `.nan`) or infinite (`inf`, `.inf`, `-inf`), as allowed.
  double as_real(bool allow_nan, bool allow_infinite) const;
  int as_integer() const;
  bool as_bool() const;
  std::string as_string() const;  // any scalar
  std::string as_identifier() const;  // [A-Za-z_][A-Za-z0-9_]*
  // One of the given words; the error lists them.
  std::string as_choice(std::initializer_list<const char*> choices) const;
  std::string as_choice(const std::vector<const char*>& choices) const;

  // Sequence access: checks the node is a sequence (of the given length when length >= 0).
  std::vector<YamlValue> items(int length = -1) const;
  std::vector<double> numbers(int length = -1) const;
  // [min, max] with min < max, both within +-kMaxRangeMagnitude.
  std::pair<double, double> range() const;

  [[noreturn]] void fail(const std::string& message) const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string context_;
};

class MapReader {
 public:
  // Checks that value is a mapping whose keys are unique and all in allowed_keys.
  MapReader(const YamlValue& value, std::initializer_list<const char*> allowed_keys);
  // The same, for a set of keys that depends on another key (a term's keys depend on its shape).
  MapReader(const YamlValue& value, const std::vector<const char*>& allowed_keys);

  bool has(const char* key) const;
  std::optional<YamlValue> optional(const char* key) const;
  YamlValue required(const char* key) const;

  // Entries in document order (for mappings whose keys are names, like output terms).
  std::vector<std::pair<YamlValue, YamlValue>> entries() const;

  const YamlValue& value() const { return value_; }

 private:
  YamlValue value_;
};

// Reads a mapping whose keys are free-form names (no allowed list), checking key uniqueness.
std::vector<std::pair<YamlValue, YamlValue>> named_entries(const YamlValue& value);

}  // namespace flcgen
