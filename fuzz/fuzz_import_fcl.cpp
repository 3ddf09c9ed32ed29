// The IEC 61131-7 .fcl reader (`flcgen import FILE.fcl`).
#include "import_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return flcgen::fuzz::import_one(data, size, flcgen::interop::Format::kFcl);
}
