// Closed-loop steps per second on one core through simulation/'s run_loop: a discrete PID on a
// 2- and a 4-state linear plant (the plant and loop cost a fuzzy controller adds to) and on the
// cart-pendulum ODE with RK4. Each run is 100,000 control periods with a step reference and
// streamed metrics, no trace. ns_per_step = 1e9 / steps_per_s.
#include <cmath>

#include <benchmark/benchmark.h>

#include "control/pid.hpp"
#include "loop/closed_loop.hpp"
#include "plant/ode.hpp"
#include "plant/plant_yaml.hpp"
#include "plant/state_space.hpp"

namespace {

using namespace flcgen::sim;

constexpr long kSteps = 100000;

flcgen::sim::PlantDescription load(const char* name) {
  const flcgen::YamlValue root = flcgen::YamlValue::load_file(std::string(FLCGEN_SOURCE_DIR "/tests/data/plants/") + name);
  return parse_plant(flcgen::MapReader(root, {"plant"}).required("plant"));
}

void report(benchmark::State& state, long steps) {
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["ns_per_step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
                         benchmark::Counter::kIs1000);
}

template <class Controller>
void run(benchmark::State& state, Plant& plant, const Signal& reference, Controller&& controller, int tracked = 0) {
  LoopOptions options;
  options.duration_s = kSteps * plant.period_s();
  options.tracked_output = tracked;
  long steps = 0;
  for (auto _ : state) {
    const LoopResult result = run_loop(plant, reference, {}, controller, options);
    benchmark::DoNotOptimize(result.metrics.iae);
    if (result.metrics.diverged) {
      state.SkipWithError(result.metrics.divergence_reason.c_str());
      break;
    }
    steps += result.metrics.samples;
  }
  report(state, steps);
}

// The DC motor of tests/data/plants (2 states), PI with output limits and anti-windup; with
// state.range(0) = 1 its sensor's noise and quantization as the file gives them, else a perfect
// sensor.
void BM_LoopStateSpace2Pid(benchmark::State& state) {
  PlantDescription d = load("dc_motor_state_space.yaml");
  if (state.range(0) == 0) d.options.sensors.clear();
  const auto plant = instantiate(d, 0.001);
  DiscretePid pid({.kp = 20.0, .ki = 400.0, .output_min = -12.0, .output_max = 12.0}, 0.001);
  run(state, *plant, Signal::step(0.01, 0.0, 1.0),
      [&pid](double r, const OutputVector& y, double) { return pid.update(r, y[0]); });
}

// Two masses on springs and dampers (4 states), force on the first, position of the second.
void BM_LoopStateSpace4Pid(benchmark::State& state) {
  Eigen::MatrixXd A(4, 4), B(4, 1), C(1, 4), D = Eigen::MatrixXd::Zero(1, 1);
  A << 0, 1, 0, 0,  //
      -20, -0.5, 10, 0.2,  //
      0, 0, 0, 1,  //
      10, 0.2, -10, -0.4;
  B << 0, 1, 0, 0;
  C << 0, 0, 1, 0;
  StateSpacePlant plant({A, B, C, D}, default_signature(4, 1, 1), {.actuators = {{-50.0, 50.0}}}, 0.001);
  DiscretePid pid({.kp = 8.0, .ki = 10.0, .kd = 2.0, .derivative_filter_s = 0.01, .output_min = -50.0, .output_max = 50.0},
                  0.001);
  run(state, plant, Signal::step(0.01, 0.0, 1.0),
      [&pid](double r, const OutputVector& y, double) { return pid.update(r, y[0]); });
}

// The plant alone: observe, set the input, step; the same 2-state motor, perfect sensor.
void BM_PlantStepStateSpace2(benchmark::State& state) {
  PlantDescription d = load("dc_motor_state_space.yaml");
  d.options.sensors.clear();
  const auto plant = instantiate(d, 0.001);
  plant->reset();
  long steps = 0;
  double u = 1.0;
  for (auto _ : state) {
    for (long k = 0; k < kSteps; ++k) {
      plant->observe();
      u = 1.0 - 0.5 * plant->outputs()[0];
      plant->set_input(0, u);
      plant->step();
    }
    benchmark::DoNotOptimize(plant->outputs()[0]);
    steps += kSteps;
  }
  report(state, steps);
}

// The cart pendulum of tests/data/plants (4 states, three definitions, sin and cos), RK4 with
// state.range(0) substeps, its four states as outputs, full state feedback; the angle follows a
// 0.1 rad sine, so the states stay of order 1 (a response decaying to 1e-100 would time libm's
// tiny-argument shortcuts, not the plant).
void BM_LoopPendulumOde(benchmark::State& state) {
  PlantDescription d = load("cart_pendulum.yaml");
  d.ode.substeps = static_cast<int>(state.range(0));
  d.ode.outputs.clear();
  const auto plant = instantiate(d, 0.01);
  const auto feedback = [](double r, const OutputVector& y, double) {
    return 1.0 * y[0] + 2.0 * y[1] + 40.0 * (y[2] - r) + 6.0 * y[3];
  };
  run(state, *plant, Signal::sine(0.1, 0.5), feedback, 2);
}

// The floor under BM_LoopPendulumOde: the same model, RK4 and loop with the right-hand side
// compiled C++ instead of muparser expressions (what a compiled or JIT path could reach).
class NativePendulum final : public Plant {
 public:
  NativePendulum(int substeps, double period_s)
      : Plant({{"F"}, {"x", "v", "theta", "omega"}, {"x", "v", "theta", "omega"}},
              {.actuators = {{-20.0, 20.0}}, .initial_state = {0, 0, 0.1, 0}, .divergence_bounds = {{2, -1.2, 1.2}}},
              period_s, {}),
        substeps_(substeps) {
    do_reset(applied_inputs());
  }

 private:
  static void rhs(const double* x, double F, double* dx) {
    constexpr double M = 0.5, m = 0.2, l = 0.3, g = 9.81, b = 0.1;
    const double s = std::sin(x[2]), c = std::cos(x[2]);
    const double xdd = (F - b * x[1] + m * s * (l * x[3] * x[3] - g * c)) / (M + m * s * s);
    dx[0] = x[1];
    dx[1] = xdd;
    dx[2] = x[3];
    dx[3] = (g * s - xdd * c) / l;
  }
  void do_step(const InputVector& u) override {
    const double h = period_s() / substeps_;
    double k1[4], k2[4], k3[4], k4[4], stage[4];
    for (int j = 0; j < substeps_; ++j) {
      rhs(state_.data(), u[0], k1);
      for (int i = 0; i < 4; ++i) stage[i] = state_[i] + 0.5 * h * k1[i];
      rhs(stage, u[0], k2);
      for (int i = 0; i < 4; ++i) stage[i] = state_[i] + 0.5 * h * k2[i];
      rhs(stage, u[0], k3);
      for (int i = 0; i < 4; ++i) stage[i] = state_[i] + h * k3[i];
      rhs(stage, u[0], k4);
      for (int i = 0; i < 4; ++i) state_[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    do_reset(u);
  }
  void do_reset(const InputVector&) override {
    for (int i = 0; i < 4; ++i) y_[i] = state_[i];
  }
  int substeps_;
};

void BM_LoopPendulumNative(benchmark::State& state) {
  NativePendulum plant(static_cast<int>(state.range(0)), 0.01);
  const auto feedback = [](double r, const OutputVector& y, double) {
    return 1.0 * y[0] + 2.0 * y[1] + 40.0 * (y[2] - r) + 6.0 * y[3];
  };
  run(state, plant, Signal::sine(0.1, 0.5), feedback, 2);
}

}  // namespace

BENCHMARK(BM_LoopStateSpace2Pid)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoopStateSpace4Pid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlantStepStateSpace2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoopPendulumOde)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoopPendulumNative)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
