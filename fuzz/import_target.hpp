// The body of the three import targets (.fis, .fll, .fcl): import_text as `flcgen import` calls
// it, then the float engine on what it accepted.
#pragma once

#include "fuzz_support.hpp"
#include "interop/interop.hpp"

namespace flcgen::fuzz {

inline int import_one(const std::uint8_t* data, std::size_t size, interop::Format format) {
  Spec spec;
  try {
    spec = interop::import_text(as_text(data, size), std::string("fuzz.") + interop::format_name(format), format);
  } catch (const SpecError&) {
    return 0;
  }
  evaluate_everywhere(spec);
  return 0;
}

// import -> export -> import in one format: where the export succeeds, the second import must
// succeed and give the first import's spec, bit for bit (the property tests/interop checks on its
// own controllers); any difference is a finding.
inline int round_trip_one(const std::uint8_t* data, std::size_t size, interop::Format format) {
  const std::string extension = std::string(".") + interop::format_name(format);
  Spec first;
  try {
    first = interop::import_text(as_text(data, size), "first" + extension, format);
  } catch (const SpecError&) {
    return 0;
  }
  std::string exported;
  try {
    exported = interop::export_text(first, format);
  } catch (const SpecError&) {
    return 0;  // a construct the format cannot say, refused at its term or rule
  }
  Spec second;
  try {
    second = interop::import_text(exported, "second" + extension, format);
  } catch (const SpecError& e) {
    finding(std::string("the export does not import again: ") + e.what() + "\n--- export:\n" + exported);
  }
  if (const std::string difference = spec_difference(first, second); !difference.empty())
    finding("import -> export -> import changed the spec: " + difference + "\n--- export:\n" + exported);
  return 0;
}

}  // namespace flcgen::fuzz
