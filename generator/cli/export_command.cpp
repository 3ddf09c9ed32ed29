#include <iostream>

#include "cli/commands.hpp"
#include "common/atomic_file.hpp"
#include "interop/interop.hpp"
#include "spec/spec_loader.hpp"

namespace flcgen {

int run_export(const ExportOptions& options) {
  const interop::Format format =
      options.to.empty() ? interop::format_of_path(options.output_path) : *interop::format_from_name(options.to);
  const Spec spec = load_spec(options.spec_path);
  OutputSet outputs;
  outputs.add_input(options.spec_path);
  outputs.add_file(options.output_path, interop::export_text(spec, format));
  outputs.commit();
  std::cout << options.spec_path << " -> " << options.output_path << " (" << interop::format_name(format) << ")\n";
  return 0;
}

}  // namespace flcgen
