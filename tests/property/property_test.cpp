// Random valid specs (random_spec.hpp) against the properties in property_checks.hpp: a few
// thousand in the normal suite; PropertyLong (CTest label `exhaustive`) takes 10^5.
#include "property/property_checks.hpp"

namespace flcgen::property {
namespace {

// Disjoint seed ranges per test, so the long run adds specs rather than repeating the short ones.
constexpr std::uint64_t kEngineSeeds = 1'000'000, kSimulationSeeds = 2'000'000, kFixedSeeds = 3'000'000;
constexpr std::uint64_t kLongOffset = 10'000'000;

void record(const Tally& tally) {
  ::testing::Test::RecordProperty("specs", std::to_string(tally.specs));
  ::testing::Test::RecordProperty("check_clean", std::to_string(tally.check_clean));
  ::testing::Test::RecordProperty("evaluations", std::to_string(tally.evaluations));
  ::testing::Test::RecordProperty("outside_declared_range", std::to_string(tally.outside_declared_range));
  ::testing::Test::RecordProperty("empty_sets", std::to_string(tally.empty_sets));
  ::testing::Test::RecordProperty("simulated_steps", std::to_string(tally.simulated_steps));
  ::testing::Test::RecordProperty("fixed_accepted", std::to_string(tally.fixed_accepted));
  ::testing::Test::RecordProperty("fixed_refused", std::to_string(tally.fixed_refused));
  ::testing::Test::RecordProperty("fixed_exact", std::to_string(tally.fixed_exact));
  ::testing::Test::RecordProperty("fixed_vectors", std::to_string(tally.fixed_vectors));
  ::testing::Test::RecordProperty("worst_interpolation_error_over_bound",
                                  std::to_string(tally.worst_interpolation_error_over_bound));
  ::testing::Test::RecordProperty("worst_exact_error_over_bound", std::to_string(tally.worst_exact_error_over_bound));
  std::printf("%ld specs (%ld check-clean), %ld evaluations (%ld outside the declared range, linear or weighted "
              "sum), %ld closed-loop steps; fixed point: %ld accepted (%ld exact), %ld refused, %ld vectors, worst "
              "error / bound %.3f (interpolation), %.3f (exact tables)\n",
              tally.specs, tally.check_clean, tally.evaluations, tally.outside_declared_range, tally.simulated_steps,
              tally.fixed_accepted, tally.fixed_exact, tally.fixed_refused, tally.fixed_vectors,
              tally.worst_interpolation_error_over_bound, tally.worst_exact_error_over_bound);
}

Tally engine_run(std::uint64_t first_seed, long count) {
  Tally tally;
  for (std::uint64_t seed = first_seed; seed < first_seed + static_cast<std::uint64_t>(count); ++seed) {
    Spec spec;
    std::string yaml;
    if (!load_random_spec(seed, GeneratorOptions{}, spec, yaml)) continue;
    ++tally.specs;
    if (check_clean(spec)) ++tally.check_clean;
    check_engine(seed, spec, yaml, tally);
    if (::testing::Test::HasFailure() && tally.specs > 50) break;  // the first failures say enough
  }
  return tally;
}

Tally simulation_run(std::uint64_t first_seed, long count) {
  Tally tally;
  GeneratorOptions options;
  options.robot_roles = true;
  for (std::uint64_t seed = first_seed; seed < first_seed + static_cast<std::uint64_t>(count); ++seed) {
    Spec spec;
    std::string yaml;
    if (!load_random_spec(seed, options, spec, yaml)) continue;
    ++tally.specs;
    if (check_clean(spec)) ++tally.check_clean;
    check_simulation(seed, spec, yaml, tally);
    if (::testing::Test::HasFailure() && tally.specs > 50) break;
  }
  return tally;
}

// A third of the specs in the form whose knots table `generate` calls exact (`grid: auto`); the
// others with the grid given (knots, or uniform cells), which `generate` takes without the
// search for a table within tolerance_lsb: that search takes seconds to minutes a spec when it
// fails, as it does for most random smooth or Mamdani surfaces at 1 LSB in 4096 bytes.
Tally fixed_point_run(std::uint64_t first_seed, long count) {
  Tally tally;
  for (std::uint64_t seed = first_seed; seed < first_seed + static_cast<std::uint64_t>(count); ++seed) {
    GeneratorOptions options;
    options.max_inputs = 3;
    options.exact_table_form = seed % 3 == 0;
    Spec spec;
    std::string yaml;
    if (!load_random_spec(seed, options, spec, yaml)) continue;
    ++tally.specs;
    FixedPointSection section;
    // A smaller budget than the default 4096 bytes: it bounds the search (each step samples the
    // whole surface) where an exact-looking spec turns out not to be.
    section.max_table_bytes = 1024;
    yaml += "fixed_point:\n  max_table_bytes: 1024\n";
    if (!options.exact_table_form) {
      Random r(seed ^ 0x9e1du);
      section.grid = r.chance(0.5) ? GridKind::kKnots : GridKind::kUniform;
      // Cells of 2^bits codes, few enough that the table stays small: 2^15 codes per axis.
      const int smallest_bits = spec.inputs.size() == 1 ? 6 : spec.inputs.size() == 2 ? 9 : 12;
      for (const InputVariable& input : spec.inputs) section.uniform_cell_bits[input.name] = r.integer(smallest_bits, 14);
      yaml += "  grid: " + std::string(section.grid == GridKind::kKnots ? "knots" : "uniform") + "\n";
      if (section.grid == GridKind::kUniform) {
        yaml += "  uniform_cell_bits: {";
        for (const auto& [name, bits] : section.uniform_cell_bits)
          yaml += name + ": " + std::to_string(bits) + (name == section.uniform_cell_bits.rbegin()->first ? "" : ", ");
        yaml += "}\n";
      }
    }
    spec.fixed_point = section;
    check_fixed_point(seed, spec, yaml, tally);
    if (::testing::Test::HasFailure() && tally.specs > 50) break;
  }
  return tally;
}

TEST(EngineProperty, RandomSpecsGiveFiniteOutputsInRange) {
  const Tally tally = engine_run(kEngineSeeds, 3000);
  record(tally);
  EXPECT_EQ(tally.specs, 3000);
  EXPECT_GT(tally.check_clean, 1000);  // the property is about check-clean specs: enough of them
  EXPECT_GT(tally.evaluations, 400'000);
}

TEST(EngineProperty, RandomSpecsSimulateWithFiniteOutputs) {
  const Tally tally = simulation_run(kSimulationSeeds, 600);
  record(tally);
  EXPECT_EQ(tally.specs, 600);
  EXPECT_GT(tally.check_clean, 200);
  EXPECT_GT(tally.simulated_steps, 100'000);
}

TEST(FixedPointProperty, AcceptedSpecsStayWithinTheirErrorBound) {
  const Tally tally = fixed_point_run(kFixedSeeds, 150);
  record(tally);
  EXPECT_EQ(tally.specs, 150);
  EXPECT_GT(tally.fixed_accepted, 100);
  EXPECT_GT(tally.fixed_exact, 20);
}

TEST(PropertyLong, EngineOnThirtyThousandSpecs) {
  const Tally tally = engine_run(kEngineSeeds + kLongOffset, 30'000);
  record(tally);
  EXPECT_EQ(tally.specs, 30'000);
  EXPECT_GT(tally.check_clean, 20'000);
}

TEST(PropertyLong, SimulateTwentyThousandSpecs) {
  const Tally tally = simulation_run(kSimulationSeeds + kLongOffset, 20'000);
  record(tally);
  EXPECT_EQ(tally.specs, 20'000);
}

TEST(PropertyLong, FixedPointThreeThousandSpecs) {
  const Tally tally = fixed_point_run(kFixedSeeds + kLongOffset, 3'000);
  record(tally);
  EXPECT_EQ(tally.specs, 3'000);
}

}  // namespace
}  // namespace flcgen::property
