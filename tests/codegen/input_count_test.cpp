// The lookup-table generator's input count: the float engine evaluates any number of inputs, the
// generator 1 to 3 for the robot's firmware (1 to 8 without, tests/codegen/multi_output_test.cpp),
// and a fourth input with the robot gets a refusal that says how big the table would be.
#include <gtest/gtest.h>

#include "fixed_point/resolved_model.hpp"
#include "fuzzy/engine.hpp"
#include "spec/spec_loader.hpp"
#include "unit/test_files.hpp"

namespace flcgen {
namespace {

using test_support::read_text;
using test_support::TempDir;

// The 3-input example with a fourth input that no rule tests.
std::string four_input_spec() {
  return test_support::replace_once(read_text("specs/examples/three_input_cross_track.yaml"), "\noutput:",
                                    "\n  - name: battery\n    unit: V\n    range: [10.0, 13.0]\n"
                                    "    terms:\n      partition:\n        names: [LOW, MID, HIGH]\n"
                                    "        peaks: [10.5, 11.5, 12.5]\n\noutput:");
}

TEST(InputCount, TheEngineEvaluatesFourInputsAndIgnoresTheUntestedOne) {
  const TempDir dir;
  const Spec four = load_spec(dir.write("four.yaml", four_input_spec()));
  const Spec three = load_spec("specs/examples/three_input_cross_track.yaml");
  ASSERT_EQ(four.inputs.size(), 4u);
  const Engine engine4(four), engine3(three);
  for (double battery : {10.0, 11.2, 13.0}) {
    const double x4[4] = {0.3, 0.8, -0.2, battery};
    const double x3[3] = {0.3, 0.8, -0.2};
    EXPECT_EQ(engine4.evaluate(x4), engine3.evaluate(x3)) << battery;
  }
}

TEST(InputCount, TheGeneratorRefusesFourInputsWithTheTableSizeItWouldNeed) {
  const TempDir dir;
  const Spec four = load_spec(dir.write("four.yaml", four_input_spec()));
  try {
    resolve_fixed_point(four, "0");
    FAIL() << "a 4-input spec was accepted";
  } catch (const SpecError& e) {
    // (3+1) * (2+1) * (3+1) * (3+1) entries of 2 bytes.
    EXPECT_NE(std::string(e.what()).find("handles 1 to 3 inputs with the robot's kinematics (8 without); this spec has 4 (a knots "
                                          "table would need about 384 bytes)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace flcgen
