// The points CSV of `flcgen eval --points` against the paper's spec (inputs heading_error and
// velocity), then the float engine at every point it reads, as eval does.
#include "cli/commands.hpp"
#include "fuzz_support.hpp"
#include "spec/spec_loader.hpp"

namespace {

const flcgen::Spec& paper_spec() {
  static const flcgen::Spec spec = flcgen::load_spec(FLCGEN_SOURCE_DIR "/specs/nguyen_vu_2021.yaml");
  return spec;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flcgen;
  static const Engine engine(paper_spec());
  std::vector<std::vector<double>> points;
  try {
    points = read_points_text(fuzz::as_text(data, size), "fuzz_points.csv", paper_spec());
  } catch (const SpecError&) {
    return 0;
  }
  volatile double sink = 0.0;
  for (const std::vector<double>& x : points) sink = sink + engine.evaluate(x.data());
  return 0;
}
