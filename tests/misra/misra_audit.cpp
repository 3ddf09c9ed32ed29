#include "misra/misra_audit.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "verify/target_runner.hpp"

namespace flcgen::misra {
namespace {

std::vector<std::string> lines_of(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string trim(const std::string& text) {
  const size_t begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t") - begin + 1);
}

std::runtime_error error_at(const std::filesystem::path& path, int line, const std::string& what) {
  return std::runtime_error(path.string() + ":" + std::to_string(line) + ": " + what);
}

// The cells of a Markdown table row "| a | b |", trimmed.
std::vector<std::string> cells_of(const std::string& row) {
  std::vector<std::string> cells;
  std::string cell;
  for (size_t i = 1; i < row.size(); ++i) {
    if (row[i] == '|') {
      cells.push_back(trim(cell));
      cell.clear();
    } else {
      cell += row[i];
    }
  }
  return cells;
}

// The `code spans` of a cell, in order.
std::vector<std::string> code_spans(const std::string& cell) {
  std::vector<std::string> spans;
  for (size_t at = cell.find('`'); at != std::string::npos; at = cell.find('`', at)) {
    const size_t end = cell.find('`', at + 1);
    if (end == std::string::npos) break;
    spans.push_back(cell.substr(at + 1, end - at - 1));
    at = end + 1;
  }
  return spans;
}

Category category_from(const std::string& name) {
  if (name == "Mandatory") return Category::kMandatory;
  if (name == "Required") return Category::kRequired;
  if (name == "Advisory") return Category::kAdvisory;
  if (name == "cppcheck") return Category::kTool;
  throw std::invalid_argument(name);
}

bool is_rule_number(const std::string& rule) { return std::regex_match(rule, std::regex("[0-9]+\\.[0-9]+")); }

bool glob_matches(const std::string& glob, const std::string& file) {
  if (glob.find('/') == std::string::npos)
    return fnmatch(glob.c_str(), std::filesystem::path(file).filename().c_str(), 0) == 0;
  return fnmatch(("*" + glob).c_str(), file.c_str(), 0) == 0;
}

int find_row(const Record& record, const Finding& finding) {
  for (size_t r = 0; r < record.rows.size(); ++r) {
    const RecordRow& row = record.rows[r];
    if (row.rule != finding.rule) continue;
    if (std::none_of(row.files.begin(), row.files.end(), [&](const std::string& g) { return glob_matches(g, finding.file); }))
      continue;
    if (!row.fragments.empty() &&
        std::none_of(row.fragments.begin(), row.fragments.end(),
                     [&](const std::string& f) { return finding.source_line.find(f) != std::string::npos; }))
      continue;
    return static_cast<int>(r);
  }
  return -1;
}

// A private folder for cppcheck's dump and analysis files, so none lands beside the sources.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "flcgen_misra_XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace

const char* category_name(Category category) {
  switch (category) {
    case Category::kMandatory: return "Mandatory";
    case Category::kRequired: return "Required";
    case Category::kAdvisory: return "Advisory";
    case Category::kTool: return "cppcheck";
  }
  return "?";
}

RuleTexts load_rule_texts(const std::filesystem::path& path) {
  RuleTexts texts;
  texts.path = path;
  const std::vector<std::string> lines = lines_of(path);
  const std::regex rule_line("Rule ([0-9]+\\.[0-9]+) (Mandatory|Required|Advisory)");
  bool in_summary = false;
  for (size_t i = 0; i < lines.size(); ++i) {
    const int number = static_cast<int>(i) + 1;
    if (lines[i].rfind("Appendix A", 0) == 0) in_summary = true;
    if (lines[i].rfind("Appendix B", 0) == 0) break;
    if (!in_summary || lines[i].rfind("Rule ", 0) != 0) continue;
    std::smatch match;
    if (!std::regex_match(lines[i], match, rule_line))
      throw error_at(path, number, "expected 'Rule N.M Mandatory|Required|Advisory', got '" + lines[i] + "'");
    // misra.py takes the next line as the text only when it starts with a capital letter.
    if (i + 1 >= lines.size() || lines[i + 1].empty() || !std::isupper(static_cast<unsigned char>(lines[i + 1][0])))
      throw error_at(path, number + 1, "rule " + match[1].str() + " needs a one-line text starting with a capital letter");
    if (!texts.categories.emplace(match[1], category_from(match[2])).second)
      throw error_at(path, number, "rule " + match[1].str() + " appears twice");
  }
  if (texts.categories.empty()) throw error_at(path, 1, "no 'Rule N.M <category>' line after 'Appendix A'");
  return texts;
}

Record load_record(const std::filesystem::path& path, const RuleTexts& texts) {
  Record record;
  record.path = path;
  const std::vector<std::string> lines = lines_of(path);
  const std::vector<std::string> header = {"rule", "category", "files", "flagged line contains", "reason",
                                           "what keeps it safe"};
  size_t i = 0;
  while (i < lines.size() && lines[i] != "## Deviation record") ++i;
  if (i == lines.size()) throw error_at(path, 1, "no '## Deviation record' section");
  while (i < lines.size() && lines[i].rfind("|", 0) != 0) ++i;
  if (i == lines.size() || cells_of(lines[i]) != header)
    throw error_at(path, static_cast<int>(i) + 1, "the deviation record's table must start with | rule | category | files | "
                                                  "flagged line contains | reason | what keeps it safe |");
  i += 2;  // the header and its | --- | line
  for (; i < lines.size() && lines[i].rfind("|", 0) == 0; ++i) {
    const int number = static_cast<int>(i) + 1;
    const std::vector<std::string> cells = cells_of(lines[i]);
    if (cells.size() != header.size())
      throw error_at(path, number, "expected " + std::to_string(header.size()) + " cells, got " + std::to_string(cells.size()));
    RecordRow row;
    row.line = number;
    const std::vector<std::string> rule = code_spans(cells[0]);
    row.rule = rule.empty() ? cells[0] : rule.front();
    try {
      row.category = category_from(cells[1]);
    } catch (const std::invalid_argument&) {
      throw error_at(path, number, "category '" + cells[1] + "' is not Mandatory, Required, Advisory or cppcheck");
    }
    if (is_rule_number(row.rule)) {
      const auto known = texts.categories.find(row.rule);
      if (known == texts.categories.end())
        throw error_at(path, number, "rule " + row.rule + " is not one cppcheck's MISRA addon checks (" + texts.path.string() + ")");
      if (known->second != row.category)
        throw error_at(path, number, "rule " + row.rule + " is " + category_name(known->second) + ", not " + cells[1]);
    } else if (row.category != Category::kTool) {
      throw error_at(path, number, "'" + row.rule + "' is no MISRA rule number: its category must be cppcheck");
    }
    row.files = code_spans(cells[2]);
    if (row.files.empty()) throw error_at(path, number, "the files cell needs at least one `glob`");
    if (cells[3] != "any") {
      row.fragments = code_spans(cells[3]);
      if (row.fragments.empty()) throw error_at(path, number, "the flagged-line cell needs `fragments` or 'any'");
    }
    row.reason = cells[4];
    row.safety = cells[5];
    if (row.reason.empty() || row.safety.empty()) throw error_at(path, number, "a deviation needs its reason and what keeps it safe");
    record.rows.push_back(row);
  }
  if (record.rows.empty()) throw error_at(path, static_cast<int>(i) + 1, "the deviation record has no rows");
  return record;
}

std::vector<std::string> suppression_lines(const Record& record) {
  std::vector<std::string> out;
  for (const RecordRow& row : record.rows) {
    const std::string id = is_rule_number(row.rule) ? "misra-c2012-" + row.rule : row.rule;
    for (const std::string& glob : row.files) {
      const std::string line = glob == "nofile" ? id : id + ":" + (glob.find('/') == std::string::npos ? glob : "*" + glob);
      if (std::find(out.begin(), out.end(), line) == out.end()) out.push_back(line);
    }
  }
  return out;
}

std::vector<std::string> read_suppressions(const std::filesystem::path& path) {
  std::vector<std::string> out;
  for (const std::string& raw : lines_of(path)) {
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#' || line.rfind("//", 0) == 0) continue;
    out.push_back(line);
  }
  return out;
}

std::vector<const Finding*> Audit::unrecorded() const {
  std::vector<const Finding*> out;
  for (const Finding& f : findings)
    if (f.record_row < 0) out.push_back(&f);
  return out;
}

size_t Audit::count(Category category) const {
  return static_cast<size_t>(std::count_if(findings.begin(), findings.end(), [&](const Finding& f) { return f.category == category; }));
}

std::map<std::pair<std::string, std::string>, size_t> Audit::per_file_and_rule() const {
  std::map<std::pair<std::string, std::string>, size_t> out;
  for (const Finding& f : findings) ++out[{std::filesystem::path(f.file).filename().string(), f.rule}];
  return out;
}

std::string Audit::unrecorded_text() const {
  std::string out;
  for (const Finding* f : unrecorded())
    out += f->file + ":" + std::to_string(f->line) + ":" + std::to_string(f->column) + ": " + f->rule + " (" +
           category_name(f->category) + "): " + trim(f->source_line) + "\n";
  return out;
}

std::string Audit::table() const {
  std::map<std::pair<std::string, std::string>, std::pair<size_t, size_t>> rows;  // -> findings, recorded
  std::map<std::string, Category> categories;
  for (const Finding& f : findings) {
    auto& row = rows[{std::filesystem::path(f.file).filename().string(), f.rule}];
    ++row.first;
    if (f.record_row >= 0) ++row.second;
    categories[f.rule] = f.category;
  }
  std::ostringstream out;
  out << "file\trule\tcategory\tfindings\trecorded\n";
  for (const auto& [key, counts] : rows)
    out << key.first << '\t' << key.second << '\t' << category_name(categories[key.second]) << '\t' << counts.first << '\t'
        << counts.second << '\n';
  return out.str();
}

Audit run_audit(const std::vector<std::string>& sources, const AuditOptions& options, const RuleTexts& texts,
                const Record& record) {
  if (sources.empty()) throw std::invalid_argument("misra audit: no sources");
  const ScratchDir scratch;
  const std::filesystem::path addon = scratch.path() / "misra.json";
  {
    std::ofstream json(addon);
    json << "{\"script\": \"misra.py\", \"args\": [\"--rule-texts=" << std::filesystem::absolute(texts.path).string() << "\"]}\n";
    if (!json) throw std::runtime_error("cannot write " + addon.string());
  }
  const std::filesystem::path build_dir = scratch.path() / "build";
  std::filesystem::create_directory(build_dir);
  std::vector<std::string> argv = {options.cppcheck, "--addon=" + addon.string(), "--enable=all", "--std=c99", "--quiet",
                                   "--cppcheck-build-dir=" + build_dir.string(),
                                   "--template={file}\\t{line}\\t{column}\\t{id}"};
  for (const std::string& dir : options.include_dirs) argv.push_back("-I" + dir);
  for (const std::string& define : options.defines) argv.push_back("-D" + define);
  argv.insert(argv.end(), sources.begin(), sources.end());

  Audit audit;
  const verify::CommandResult run = verify::run_command(argv, options.working_dir);
  audit.command = run.command;
  audit.raw_output = run.output;
  if (run.exit_status != 0) throw std::runtime_error("misra audit: '" + run.command + "' exited " + std::to_string(run.exit_status) + ":\n" + run.output);
  std::map<std::string, std::vector<std::string>> file_lines;
  std::istringstream output(run.output);
  for (std::string line; std::getline(output, line);) {
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::istringstream split(line);
    for (std::string field; std::getline(split, field, '\t');) fields.push_back(field);
    if (fields.size() < 4) throw std::runtime_error("misra audit: cannot read cppcheck's line '" + line + "' (" + run.command + ")");
    Finding f;
    f.file = fields[0];
    f.line = std::stoi(fields[1]);
    f.column = std::stoi(fields[2]);
    f.id = fields[3];
    const std::string prefix = "misra-c2012-";
    if (f.id.rfind(prefix, 0) == 0) {
      f.rule = f.id.substr(prefix.size());
      const auto known = texts.categories.find(f.rule);
      if (known == texts.categories.end())
        throw std::runtime_error("misra audit: cppcheck reports rule " + f.rule + ", which " + texts.path.string() + " lacks");
      f.category = known->second;
    } else {
      f.rule = f.id;
      f.category = Category::kTool;
    }
    if (f.file != "nofile" && f.line > 0) {
      const std::filesystem::path where = std::filesystem::path(f.file).is_absolute() ? std::filesystem::path(f.file)
                                                                                      : options.working_dir / f.file;
      auto& lines = file_lines[where.string()];
      if (lines.empty()) lines = lines_of(where);
      if (static_cast<size_t>(f.line) <= lines.size()) f.source_line = lines[static_cast<size_t>(f.line) - 1];
    }
    f.record_row = find_row(record, f);
    audit.findings.push_back(f);
  }
  std::sort(audit.findings.begin(), audit.findings.end(), [](const Finding& a, const Finding& b) {
    return std::tie(a.file, a.line, a.column, a.id) < std::tie(b.file, b.line, b.column, b.id);
  });
  return audit;
}

}  // namespace flcgen::misra
