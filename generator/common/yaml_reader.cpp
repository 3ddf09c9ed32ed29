#include "common/yaml_reader.hpp"

#include <cctype>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

#include "common/atomic_file.hpp"

namespace flcgen {
namespace {

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "an undefined value";
  }
}

// Edits (insert, delete, substitute, swap two neighbours) from a to b. Swapped letters count as
// one edit because that is a common typo ('rnage' is one edit from 'range', two from 'name').
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1] ? 1 : 0)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

template <typename Words>
std::string join(const Words& words) {
  std::string out;
  for (const char* w : words) {
    if (!out.empty()) out += ", ";
    out += w;
  }
  return out;
}

SourceLocation location_of(const YAML::Node& node, const std::string& file) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return {file, 0, 0};
  return {file, mark.line + 1, mark.column + 1};
}

// yaml-cpp's messages name the parser's state; for the common slips, say what the writer did.
// `in` reads the document from its start.
std::string syntax_hint(std::istream& in, const YAML::ParserException& e) {
  if (e.msg == YAML::ErrorMsg::END_OF_SEQ_FLOW) return " (a '[' before this point is not closed by ']')";
  if (e.msg == YAML::ErrorMsg::END_OF_MAP_FLOW) return " (a '{' before this point is not closed by '}')";
  std::string line;
  for (int i = 0; i <= e.mark.line; ++i)
    if (!std::getline(in, line)) return "";
  if (line.substr(0, line.find_first_not_of(" \t")).find('\t') != std::string::npos)
    return " (line " + std::to_string(e.mark.line + 1) + " is indented with a tab; YAML allows only spaces)";
  return "";
}

// Where each document's node starts and whether it is empty, for the walk in parse_document.
class DocumentRoots : public YAML::EventHandler {
 public:
  std::optional<YAML::Mark> mark;  // of the current document's node
  bool empty = false;

  void OnDocumentStart(const YAML::Mark&) override { mark.reset(); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& at, YAML::anchor_t) override { root(at, true); }
  void OnAlias(const YAML::Mark& at, YAML::anchor_t) override { root(at, false); }
  void OnScalar(const YAML::Mark& at, const std::string&, YAML::anchor_t, const std::string&) override {
    root(at, false);
  }
  void OnSequenceStart(const YAML::Mark& at, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    root(at, false);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& at, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    root(at, false);
  }
  void OnMapEnd() override {}

 private:
  void root(const YAML::Mark& at, bool is_empty) {
    if (mark) return;
    mark = at;
    empty = is_empty;
  }
};

std::string character_at(const std::string& text, int pos) {
  if (pos < 0 || static_cast<size_t>(pos) >= text.size()) return "the end of the file";
  const unsigned char c = static_cast<unsigned char>(text[static_cast<size_t>(pos)]);
  if (c >= 0x20 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", c);
  return std::string("the byte ") + hex;
}

// The one document of a file, as a mapping.
//
// The documents after the first are walked event by event rather than with YAML::LoadAll, which
// in yaml-cpp 0.7 loops for ever, allocating, where a ',' stands in place of a document's node
// (the parser reports an empty document and does not consume the token; fixed upstream in
// jbeder/yaml-cpp#1319). A second empty document at the same place is that loop: a syntax error.
YamlValue parse_document(const std::string& text, const std::string& path) {
  YAML::Node root;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentRoots roots;
    std::optional<int> last_empty_at;
    for (int index = 0; parser.HandleNextDocument(roots); ++index) {
      if (!roots.mark) continue;
      const YAML::Mark at = *roots.mark;
      if (roots.empty) {
        if (last_empty_at == at.pos)
          throw SpecError({path, at.line + 1, at.column + 1}, "YAML syntax error: unexpected " + character_at(text, at.pos));
        last_empty_at = at.pos;
        continue;
      }
      last_empty_at.reset();
      // YAML::Load would silently drop everything after a '---' line; what follows it is usually
      // meant to be part of the spec, and reporting it as missing would point at the wrong place.
      if (index > 0)
        throw SpecError({path, at.line + 1, at.column + 1},
                        "a second YAML document starts here, after a '---' line; expected the whole file to be one "
                        "document");
    }
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    std::istringstream in(text);
    throw SpecError({path, e.mark.line + 1, e.mark.column + 1}, "YAML syntax error: " + e.msg + syntax_hint(in, e));
  }
  if (!root.IsMap()) throw SpecError({path, 1, 1}, "expected a mapping at the top level, got " + describe(root));
  return YamlValue(root, path, "");
}

}  // namespace

YamlValue::YamlValue(YAML::Node node, std::string file, std::string context)
    : node_(std::move(node)), file_(std::move(file)), context_(std::move(context)) {}

YamlValue YamlValue::load_file(const std::string& path) {
  // Read here rather than by yaml-cpp, so that a folder or a device is refused with its path
  // instead of read forever (/dev/zero) or failing without one.
  return parse_document(read_file(path), path);
}

YamlValue YamlValue::load_text(const std::string& text, const std::string& path) { return parse_document(text, path); }

SourceLocation YamlValue::where() const { return location_of(node_, file_); }

void YamlValue::fail(const std::string& message) const {
  throw SpecError(where(), context_.empty() ? message : context_ + ": " + message);
}

double YamlValue::as_number() const {
  if (!node_.IsScalar()) fail("expected a number, got " + describe(node_));
  const std::string& text = node_.Scalar();
  double value = 0.0;
  try {
    value = node_.as<double>();
  } catch (const YAML::Exception&) {
    fail("expected a number, got '" + text + "'");
  }
  if (!std::isfinite(value)) fail("expected a finite number, got '" + text + "'");
  return value;
}

double YamlValue::as_real(bool allow_nan, bool allow_infinite) const {
  if (!node_.IsScalar()) fail("expected a number, got " + describe(node_));
  std::string text = node_.Scalar();
  for (char& ch : text) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (allow_nan && (text == "nan" || text == ".nan")) return std::nan("");
  if (allow_infinite) {
    if (text == "inf" || text == ".inf" || text == "+inf" || text == "+.inf") return HUGE_VAL;
    if (text == "-inf" || text == "-.inf") return -HUGE_VAL;
  }
  return as_number();
}

int YamlValue::as_integer() const {
  if (!node_.IsScalar()) fail("expected an integer, got " + describe(node_));
  try {
    return node_.as<int>();
  } catch (const YAML::Exception&) {
    fail("expected an integer, got '" + node_.Scalar() + "'");
  }
}

bool YamlValue::as_bool() const {
  if (!node_.IsScalar()) fail("expected true or false, got " + describe(node_));
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    fail("expected true or false, got '" + node_.Scalar() + "'");
  }
}

std::string YamlValue::as_string() const {
  if (!node_.IsScalar()) fail("expected a string, got " + describe(node_));
  return node_.Scalar();
}

std::string YamlValue::as_identifier() const {
  if (!node_.IsScalar()) fail("expected a name, got " + describe(node_));
  const std::string& text = node_.Scalar();
  const auto is_start = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; };
  const auto is_rest = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  if (text.empty() || !is_start(text[0]) || !std::all_of(text.begin(), text.end(), is_rest))
    fail("expected a name of letters, digits and '_' that does not start with a digit, got '" + text + "'");
  return text;
}

std::string YamlValue::as_choice(std::initializer_list<const char*> choices) const {
  return as_choice(std::vector<const char*>(choices));
}

std::string YamlValue::as_choice(const std::vector<const char*>& choices) const {
  const std::string text = node_.IsScalar() ? node_.Scalar() : std::string();
  for (const char* c : choices)
    if (node_.IsScalar() && text == c) return text;
  fail("expected one of " + join(choices) + ", got " + describe(node_));
}

std::vector<YamlValue> YamlValue::items(int length) const {
  if (!node_.IsSequence()) fail("expected a list, got " + describe(node_));
  if (length >= 0 && static_cast<int>(node_.size()) != length)
    fail("expected a list of " + std::to_string(length) + " values, got " + std::to_string(node_.size()));
  std::vector<YamlValue> out;
  for (size_t i = 0; i < node_.size(); ++i)
    out.emplace_back(node_[i], file_, context_ + "[" + std::to_string(i) + "]");
  return out;
}

std::vector<double> YamlValue::numbers(int length) const {
  std::vector<double> out;
  for (const YamlValue& item : items(length)) out.push_back(item.as_number());
  return out;
}

std::pair<double, double> YamlValue::range() const {
  const std::vector<double> ends = numbers(2);
  if (!(ends[0] < ends[1]))
    fail("expected [min, max] with min < max, got [" + node_[0].Scalar() + ", " + node_[1].Scalar() + "]");
  if (std::abs(ends[0]) > kMaxRangeMagnitude || std::abs(ends[1]) > kMaxRangeMagnitude)
    fail("expected [min, max] with both ends within -1e150 and 1e150 (wider ranges overflow the engine's "
         "arithmetic), got [" + node_[0].Scalar() + ", " + node_[1].Scalar() + "]");
  return {ends[0], ends[1]};
}

std::vector<std::pair<YamlValue, YamlValue>> named_entries(const YamlValue& value) {
  if (!value.is_map()) value.fail("expected a mapping, got " + describe(value.node()));
  std::vector<std::pair<YamlValue, YamlValue>> out;
  std::map<std::string, int> first_line;
  const std::string prefix = value.context().empty() ? "" : value.context() + ".";
  for (const auto& entry : value.node()) {
    YamlValue key(entry.first, value.file(), value.context());
    const std::string name = key.as_string();
    const auto [first, inserted] = first_line.emplace(name, key.where().line);
    if (!inserted) key.fail("duplicate key '" + name + "' (first at line " + std::to_string(first->second) + ")");
    out.emplace_back(key, YamlValue(entry.second, value.file(), prefix + name));
  }
  return out;
}

MapReader::MapReader(const YamlValue& value, std::initializer_list<const char*> allowed_keys)
    : MapReader(value, std::vector<const char*>(allowed_keys)) {}

MapReader::MapReader(const YamlValue& value, const std::vector<const char*>& allowed_keys) : value_(value) {
  for (const auto& [key, item] : named_entries(value)) {
    const std::string name = key.as_string();
    const bool known = std::any_of(allowed_keys.begin(), allowed_keys.end(),
                                   [&](const char* allowed) { return name == allowed; });
    if (known) continue;
    std::string hint;
    size_t best = 3;  // hint only within 2 edits: further away a guess is more often wrong than right
    for (const char* allowed : allowed_keys) {
      const size_t distance = edit_distance(name, allowed);
      if (distance < best) {
        best = distance;
        hint = std::string(" (did you mean '") + allowed + "'?)";
      }
    }
    key.fail("unknown key '" + name + "'" + hint + "; expected one of " + join(allowed_keys));
  }
}

bool MapReader::has(const char* key) const { return static_cast<bool>(value_.node()[key]); }

std::optional<YamlValue> MapReader::optional(const char* key) const {
  YAML::Node child = value_.node()[key];
  if (!child) return std::nullopt;
  const std::string context = value_.context().empty() ? key : value_.context() + "." + key;
  return YamlValue(child, value_.file(), context);
}

YamlValue MapReader::required(const char* key) const {
  std::optional<YamlValue> child = optional(key);
  if (!child) value_.fail(std::string("missing required field '") + key + "'");
  return *child;
}

std::vector<std::pair<YamlValue, YamlValue>> MapReader::entries() const { return named_entries(value_); }

}  // namespace flcgen
