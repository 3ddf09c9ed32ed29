// The fuzzylite .fll reader (`flcgen import FILE.fll`).
#include "import_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return flcgen::fuzz::import_one(data, size, flcgen::interop::Format::kFll);
}
