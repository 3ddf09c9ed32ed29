// "No heap in the step": every allocation of the program is counted, and a run of N steps must
// allocate exactly as much as a run of 10 N, for every plant kind, the PID and the loop.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "control/pid.hpp"
#include "loop/closed_loop.hpp"
#include "plant_test_util.hpp"

namespace {
std::atomic<long> allocations{0};
}  // namespace

// Replacing the global allocation functions counts every allocation, muparser's included.
void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace flcgen::sim {
namespace {

long allocations_of_a_run(const PlantDescription& d, double period, long steps, bool with_trace) {
  const auto plant = instantiate(d, period, Variant::trial(1, 2));
  DiscretePid pid({.kp = 1.0, .ki = 0.5, .kd = 0.1, .derivative_filter_s = 0.05, .output_min = -10, .output_max = 10}, period);
  LoopOptions options;
  options.duration_s = static_cast<double>(steps) * period;
  options.record_trace = with_trace;
  const std::vector<Disturbance> disturbances = {{Disturbance::Target::kInput, 0, Signal::noise(0.01)},
                                                 {Disturbance::Target::kOutput, 0, Signal::sine(0.01, 1.0)}};
  const Signal reference = Signal::step(0.1, 0.0, 0.5) + Signal::piecewise_linear({{0, 0}, {1, 0.1}, {2, 0}});
  const long before = allocations.load();
  const LoopResult r = run_loop(*plant, reference, disturbances,
                                [&](double ref, const OutputVector& y, double) { return pid.update(ref, y[0]); }, options);
  const long after = allocations.load();
  EXPECT_FALSE(r.metrics.diverged) << r.metrics.divergence_reason;
  EXPECT_EQ(r.metrics.samples, steps);
  return after - before;
}

TEST(NoHeap, AStepAllocatesNothing) {
  for (const char* name : {"dc_motor_state_space.yaml", "dc_motor_transfer_function.yaml", "water_tank.yaml",
                           "thermal_dead_time.yaml"}) {
    const PlantDescription d = testing::load_plant(name);
    for (bool trace : {false, true}) {
      const long short_run = allocations_of_a_run(d, 0.01, 100, trace);
      const long long_run = allocations_of_a_run(d, 0.01, 1000, trace);
      EXPECT_EQ(short_run, long_run) << name << (trace ? " with trace" : "");
      EXPECT_GT(short_run, 0) << name;  // the counting works: the run's set-up allocates
    }
  }
}

}  // namespace
}  // namespace flcgen::sim
