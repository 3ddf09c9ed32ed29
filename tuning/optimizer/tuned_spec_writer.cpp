#include "optimizer/tuned_spec_writer.hpp"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "common/number_format.hpp"

namespace flcgen {
namespace {

struct Patch {
  size_t offset, length;
  std::string text;
};

class Patcher {
 public:
  explicit Patcher(const std::string& text) : text_(text) {
    line_start_.push_back(0);
    for (size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') line_start_.push_back(i + 1);
  }

  // Replaces the plain scalar that `node` was parsed from, after checking it reads as `old_value`.
  void replace(const YAML::Node& node, double old_value, double new_value) {
    if (old_value == new_value) return;
    const YAML::Mark mark = node.Mark();
    const size_t offset = line_start_.at(static_cast<size_t>(mark.line)) + static_cast<size_t>(mark.column);
    size_t end = offset;
    while (end < text_.size() && std::string(",]} \t\r\n#").find(text_[end]) == std::string::npos) ++end;
    const std::string token = text_.substr(offset, end - offset);
    char* parsed_end = nullptr;
    const double parsed = std::strtod(token.c_str(), &parsed_end);
    if (token.empty() || *parsed_end != '\0' || parsed != old_value)
      throw std::runtime_error("line " + std::to_string(mark.line + 1) + ": cannot rewrite '" + token +
                               "' in place (expected the plain number " + format_number(old_value) + ")");
    patches_.push_back({offset, end - offset, format_number(new_value)});
  }

  std::string apply() {
    std::sort(patches_.begin(), patches_.end(), [](const Patch& a, const Patch& b) { return a.offset > b.offset; });
    std::string out = text_;
    for (size_t i = 0; i < patches_.size(); ++i) {
      if (i > 0 && patches_[i].offset == patches_[i - 1].offset) continue;  // a value shared by several terms
      out.replace(patches_[i].offset, patches_[i].length, patches_[i].text);
    }
    return out;
  }

 private:
  const std::string& text_;
  std::vector<size_t> line_start_;
  std::vector<Patch> patches_;
};

}  // namespace

std::string write_tuned_spec(const std::string& original_text, const Spec& original, const Spec& tuned,
                             const std::string& banner) {
  const YAML::Node root = YAML::Load(original_text);
  Patcher patcher(original_text);

  for (size_t i = 0; i < original.inputs.size(); ++i) {
    std::map<double, double> moved;  // original breakpoint -> tuned breakpoint
    for (size_t t = 0; t < original.inputs[i].terms.size(); ++t) {
      if (!original.inputs[i].terms[t].piecewise_linear()) continue;  // smooth parameters are never tuned
      for (int k = 0; k < original.inputs[i].terms[t].point_count(); ++k)
        moved[original.inputs[i].terms[t].points[k]] = tuned.inputs[i].terms[t].points[k];
    }
    const YAML::Node terms = root["inputs"][i]["terms"];
    const auto rewrite = [&](const YAML::Node& number) {
      const double old_value = number.as<double>();
      patcher.replace(number, old_value, moved.at(old_value));
    };
    if (terms.IsMap()) {
      for (const YAML::Node& peak : terms["partition"]["peaks"]) rewrite(peak);
    } else {
      for (const YAML::Node& term : terms)
        for (const YAML::Node& point : term["points"]) rewrite(point);
    }
  }
  // Only constants are tuned (load_spec refuses tuning.output for linear and Mamdani outputs).
  const OutputVariable& output = original.outputs[0];
  for (size_t t = 0; t < output.terms.size() && original.outputs.size() == 1 && output.is_constant_sugeno(); ++t) {
    const YAML::Node number = root["output"]["terms"][output.terms[t].name];
    patcher.replace(number, output.terms[t].value, tuned.outputs[0].terms[t].value);
  }
  const auto rewrite_guidance = [&](const char* key, double old_value, double new_value) {
    if (old_value == new_value) return;
    const YAML::Node number = root["guidance"][key];
    if (!number)
      throw std::runtime_error(std::string("guidance.") + key + " is tuned but not written in the spec; add it (e.g. " +
                               key + ": " + format_number(old_value) + ") so the tuned value has a place");
    patcher.replace(number, old_value, new_value);
  };
  for (const GuidanceField& field : kGuidanceFields)
    rewrite_guidance(field.key, original.guidance.*field.member, tuned.guidance.*field.member);

  std::string header;
  size_t start = 0;
  while (start < banner.size()) {
    const size_t end = banner.find('\n', start);
    header += "# " + banner.substr(start, end == std::string::npos ? std::string::npos : end - start) + "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return header + "#\n" + patcher.apply();
}

}  // namespace flcgen
