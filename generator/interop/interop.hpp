// Interoperability with the fuzzy-logic tools users already have: MATLAB/Octave .fis, fuzzylite
// .fll and IEC 61131-7 FCL, read into a flcgen Spec and written back from one.
//
// Import keeps each format's meaning: a .fis file MATLAB's, an .fll or .fcl file fuzzylite 6's
// (Spec::semantics). It is exact or it fails: a construct flcgen cannot represent is a SpecError
// that names the construct and its file:line:col, never a silent approximation.
#pragma once

#include <optional>
#include <string>

#include "spec/spec.hpp"

namespace flcgen::interop {

enum class Format { kFis, kFll, kFcl };
const char* format_name(Format format);  // "fis", "fll", "fcl"
// The format a file name's extension says (.fis, .fll, .fcl, any case); throws SpecError naming
// the path and the extensions it expected.
Format format_of_path(const std::string& path);
// Parses "fis" / "fll" / "fcl" (a --from / --to value).
std::optional<Format> format_from_name(const std::string& name);

// Reads a controller. `path` is used for messages (file:line:col) and as Spec::source_path.
Spec import_text(const std::string& text, const std::string& path, Format format);
Spec import_file(const std::string& path, std::optional<Format> format = std::nullopt);

// Writes a controller; throws SpecError (at the offending term or rule) when the format cannot
// express something the spec uses.
std::string export_text(const Spec& spec, Format format);

// The paper's robot and look-ahead, for an imported controller whose inputs are given the robot
// simulator's roles (`flcgen import --role`): the formats have no place for a robot.
Robot placeholder_robot();
Guidance placeholder_guidance();

// The flcgen YAML spec text for a Spec (what `flcgen import -o SPEC.yaml` writes); loading it
// back with load_spec gives the same controller.
std::string spec_to_yaml(const Spec& spec);

}  // namespace flcgen::interop
