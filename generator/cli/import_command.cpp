#include <iostream>
#include <stdexcept>

#include "cli/commands.hpp"
#include "common/atomic_file.hpp"
#include "interop/interop.hpp"
#include "spec/spec_loader.hpp"

namespace flcgen {
namespace {

// "NAME=heading_error": which simulator signal an imported input stands for.
void apply_role(Spec& spec, const std::string& assignment) {
  const size_t equals = assignment.find('=');
  const std::string name = assignment.substr(0, equals);
  const std::string role = equals == std::string::npos ? "" : assignment.substr(equals + 1);
  const int input = spec.input_with_name(name);
  if (equals == std::string::npos || (role != "heading_error" && role != "velocity"))
    throw std::invalid_argument("--role " + assignment + ": expected NAME=heading_error or NAME=velocity");
  if (input < 0) {
    std::string names;
    for (const InputVariable& in : spec.inputs) names += (names.empty() ? "" : ", ") + in.name;
    throw std::invalid_argument("--role " + assignment + ": the controller has no input '" + name + "'; expected one of " +
                                names);
  }
  spec.inputs[static_cast<size_t>(input)].role = role == "heading_error" ? InputRole::kHeadingError : InputRole::kVelocity;
}

}  // namespace

int run_import(const ImportOptions& options) {
  std::optional<interop::Format> format;
  if (!options.from.empty()) format = interop::format_from_name(options.from);
  Spec spec = interop::import_file(options.input_path, format);
  for (const std::string& role : options.roles) apply_role(spec, role);
  if (!options.roles.empty()) {
    // The robot simulator drives the paper's robot: the formats have no place for one.
    spec.robot = interop::placeholder_robot();
    spec.guidance = interop::placeholder_guidance();
  }
  validate_spec(spec);  // the same checks as loading the written file, located in the source file
  for (const auto& [where, note] : spec.import_notes) std::cerr << where.str() << ": note: " << note << "\n";
  OutputSet outputs;
  outputs.add_input(options.input_path);
  outputs.add_file(options.output_path, interop::spec_to_yaml(spec));
  // A safety net under every reader: the staged file is loaded as `check` will load it, and a
  // spec that does not load is not written (a reader that lets through what the YAML loader
  // refuses, a constant outside the output's range, is a bug to fix there, not a file to leave).
  try {
    load_spec(outputs.staged_path(options.output_path));
  } catch (const SpecError& e) {
    throw SpecError({options.input_path, 0, 0}, "the imported controller is not a valid flcgen spec, so " +
                                                    options.output_path + " is not written: " + e.message() +
                                                    " (line " + std::to_string(e.where().line) +
                                                    " of the spec it would write)");
  }
  outputs.commit();
  std::cout << options.input_path << ": " << spec.inputs.size() << " inputs, " << spec.outputs.size() << " output"
            << (spec.outputs.size() == 1 ? "" : "s") << ", " << spec.rules.size() << " rules (" << semantics_name(spec.semantics)
            << " semantics) -> " << options.output_path << "\n";
  return 0;
}

}  // namespace flcgen
