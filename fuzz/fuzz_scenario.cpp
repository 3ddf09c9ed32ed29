// The scenario loader (`simulate --scenario`), then the reference path it builds, sampled before
// its start, along it and past its end as the simulator's look-ahead does.
#include "fuzz_support.hpp"
#include "simulator/path.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flcgen;
  Scenario scenario;
  try {
    scenario = load_scenario_text(fuzz::as_text(data, size), "fuzz_scenario.yaml");
  } catch (const SpecError&) {
    return 0;
  }
  const ReferencePath& path = scenario.path;
  ReferencePath::Cursor cursor(path);
  volatile double sink = 0.0;
  for (int k = -2; k <= 18; ++k) {
    const double s = path.length_m() * k / 16.0;
    sink = sink + path.sample(s).heading_rad;
    sink = sink + cursor.sample(s).position.x();
  }
  return 0;
}
