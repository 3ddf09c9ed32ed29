// The MATLAB/Octave .fis reader (`flcgen import FILE.fis`).
#include "import_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return flcgen::fuzz::import_one(data, size, flcgen::interop::Format::kFis);
}
