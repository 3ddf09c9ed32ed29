// misra_audit: the MISRA C:2012 audit of tests/misra on any C sources, from the repository root.
//
//   build/tests/misra/misra_audit [--generated] [-I DIR]... [-D NAME=VALUE]... FILE.c...
//
// Prints the findings per file and rule (category, how many, how many the record covers) and
// the unrecorded ones; exits 1 when a finding is not in docs/misra.md's record or, with
// --generated (generated C), when any finding is mandatory or required; 2 on bad usage.
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "misra/misra_audit.hpp"

int main(int argc, char** argv) {
  using namespace flcgen;
  bool generated = false;
  misra::AuditOptions options;
  options.working_dir = std::filesystem::current_path();
  std::vector<std::string> sources;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--generated") {
      generated = true;
    } else if ((arg == "-I" || arg == "-D") && i + 1 < argc) {
      (arg == "-I" ? options.include_dirs : options.defines).push_back(argv[++i]);
    } else if (arg.rfind("-I", 0) == 0 && arg.size() > 2) {
      options.include_dirs.push_back(arg.substr(2));
    } else if (arg.rfind("-D", 0) == 0 && arg.size() > 2) {
      options.defines.push_back(arg.substr(2));
    } else if (!arg.empty() && arg[0] == '-') {
      std::cerr << "misra_audit: unknown option '" << arg << "'\n";
      return 2;
    } else {
      sources.push_back(arg);
    }
  }
  if (sources.empty()) {
    std::cerr << "usage: misra_audit [--generated] [-I DIR]... [-D NAME=VALUE]... FILE.c...  (from the repository root)\n";
    return 2;
  }
  try {
    const misra::RuleTexts texts = misra::load_rule_texts("tests/misra/rule_texts.txt");
    const misra::Record record = misra::load_record("docs/misra.md", texts);
    const misra::Audit audit = misra::run_audit(sources, options, texts, record);
    std::cout << audit.table();
    const size_t strict = audit.count(misra::Category::kMandatory) + audit.count(misra::Category::kRequired);
    std::cout << audit.findings.size() << " findings: " << audit.count(misra::Category::kMandatory) << " mandatory, "
              << audit.count(misra::Category::kRequired) << " required, " << audit.count(misra::Category::kAdvisory)
              << " advisory, " << audit.count(misra::Category::kTool) << " cppcheck; " << audit.unrecorded().size()
              << " not in docs/misra.md's record\n"
              << audit.unrecorded_text();
    return audit.unrecorded().empty() && (!generated || strict == 0) ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "misra_audit: " << e.what() << "\n";
    return 2;
  }
}
