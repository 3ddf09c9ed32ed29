// The MISRA C:2012 audit of C sources: cppcheck's MISRA addon (cppcheck 2.10, Debian 12) run with
// flcgen's rule summaries (tests/misra/rule_texts.txt), every finding classified by its rule's
// category and matched against the deviation record, the table of docs/misra.md.
//
//   const misra::Record record = misra::load_record("docs/misra.md");
//   const misra::RuleTexts texts = misra::load_rule_texts("tests/misra/rule_texts.txt");
//   const misra::Audit audit = misra::run_audit({"nv_flc.c"}, {.working_dir = dir}, texts, record);
//   audit.unrecorded().empty(), audit.count(misra::Category::kRequired) == 0
//
// A finding is recorded when a row of the record names its rule (a MISRA rule number or one of
// cppcheck's own check ids), one of the row's file globs matches its file and, when the row lists
// line fragments, its source line contains one of them. Nothing is suppressed inside cppcheck, so
// the counts cover every finding, recorded or not.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace flcgen::misra {

enum class Category { kMandatory, kRequired, kAdvisory, kTool };  // kTool: cppcheck's own check
const char* category_name(Category category);  // "Mandatory", ..., "cppcheck"

// Rule number ("10.1") -> category, as rule_texts.txt states it.
struct RuleTexts {
  std::filesystem::path path;
  std::map<std::string, Category> categories;
};
// Throws std::runtime_error (path:line: what) when a rule lacks its category or its text line.
RuleTexts load_rule_texts(const std::filesystem::path& path);

struct RecordRow {
  int line = 0;                     // in the record's file, for messages
  std::string rule;                 // "2.5", or a cppcheck id such as "unusedFunction"
  Category category = Category::kTool;
  std::vector<std::string> files;   // globs; without '/' they match the file name, else a path suffix
  std::vector<std::string> fragments;  // the flagged line contains one of these; empty: any line
  std::string reason, safety;
};
struct Record {
  std::filesystem::path path;
  std::vector<RecordRow> rows;
};
// The table under "## Deviation record" in docs/misra.md. Throws std::runtime_error (path:line:
// what was expected) on a malformed row, an unknown rule or a category that is not the rule's.
Record load_record(const std::filesystem::path& path, const RuleTexts& texts);

// cppcheck's --suppressions-list lines for the record: "misra-c2012-2.5:*_flc.h", one per rule
// and glob, in record order (a glob with a folder gets a leading * so any prefix matches).
std::vector<std::string> suppression_lines(const Record& record);
// The id:glob lines of a suppressions file, without its comments and blank lines.
std::vector<std::string> read_suppressions(const std::filesystem::path& path);

struct Finding {
  std::string file;     // as cppcheck reports it (relative to the working folder when it can)
  int line = 0, column = 0;
  std::string id;       // "misra-c2012-10.1" or cppcheck's id ("unusedFunction")
  std::string rule;     // "10.1" or the cppcheck id
  Category category = Category::kTool;
  std::string source_line;
  int record_row = -1;  // index into Record::rows, -1 when unrecorded
};

struct AuditOptions {
  std::filesystem::path working_dir;       // cppcheck runs here; sources are relative to it
  std::vector<std::string> include_dirs;   // -I
  std::vector<std::string> defines;        // -D
  std::string cppcheck = "cppcheck";
};

struct Audit {
  std::string command;
  std::string raw_output;
  std::vector<Finding> findings;

  std::vector<const Finding*> unrecorded() const;
  size_t count(Category category) const;
  // Findings per file and rule: {"nv_flc.h", "2.5"} -> 13.
  std::map<std::pair<std::string, std::string>, size_t> per_file_and_rule() const;
  // One line per finding not in the record, "file:line:column: rule (category): source".
  std::string unrecorded_text() const;
  // The counts as a table: file, rule, category, findings, recorded.
  std::string table() const;
};

// Runs cppcheck --addon=misra --enable=all --std=c99 on the sources and classifies every line of
// its output. Throws std::runtime_error when cppcheck fails to run or prints a line it cannot read.
Audit run_audit(const std::vector<std::string>& sources, const AuditOptions& options, const RuleTexts& texts,
                const Record& record);

}  // namespace flcgen::misra
