// fuzzylite .fll: import -> export -> import gives the same spec.
#include "import_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return flcgen::fuzz::round_trip_one(data, size, flcgen::interop::Format::kFll);
}
