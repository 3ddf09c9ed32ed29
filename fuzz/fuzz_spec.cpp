// The YAML spec loader, then what `flcgen check` and `flcgen eval` do with a spec it accepts:
// the rule-base lint and the float engine at the range limits and beyond.
#include "fuzz_support.hpp"
#include "lint/rule_lint.hpp"
#include "spec/spec_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flcgen;
  Spec spec;
  try {
    spec = load_spec_text(fuzz::as_text(data, size), "fuzz.yaml");
  } catch (const SpecError&) {
    return 0;
  }
  volatile std::size_t findings = lint_spec(spec).size();
  (void)findings;
  fuzz::evaluate_everywhere(spec);
  return 0;
}
