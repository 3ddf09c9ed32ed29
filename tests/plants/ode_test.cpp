// ODE plants: RK4 against closed forms and against the exact state-space plant.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "plant/ode.hpp"
#include "plant/state_space.hpp"

namespace flcgen::sim {
namespace {

OdeModel first_order(double tau, int substeps) {
  OdeModel m;
  m.states = {"y"};
  m.inputs = {"u"};
  m.parameters = {{"tau", tau, 0.0}};
  m.derivatives = {"(u - y) / tau"};
  m.substeps = substeps;
  return m;
}

TEST(OdePlant, FirstOrderMatchesTheExponentialToRk4Accuracy) {
  const double tau = 0.5, T = 0.01;
  OdePlant plant(first_order(tau, 1), {}, T);
  plant.reset();
  // On y' = (1 - y) / tau one RK4 step multiplies the distance to go by the degree-4 Taylor
  // polynomial R(z) of e^z, z = -T / tau: y_k = 1 - R^k, to rounding.
  const double z = -T / tau, R = 1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24;
  double worst_rk4 = 0.0, worst_exact = 0.0;
  for (int k = 0; k <= 500; ++k) {
    plant.observe();
    worst_rk4 = std::max(worst_rk4, std::abs(plant.outputs()[0] - (1.0 - std::pow(R, k))));
    worst_exact = std::max(worst_exact, std::abs(plant.outputs()[0] - (1.0 - std::exp(-k * T / tau))));
    plant.set_input(0, 1.0);
    plant.step();
  }
  EXPECT_LT(worst_rk4, 1e-14);
  // Against the exponential: at most k |R - e^z| e^{(k-1) z}, largest near k = 1 / |z| = 50:
  // 50 (|z|^5 / 120) / e = 4.9e-10.
  EXPECT_NEAR(worst_exact, 50 * (std::pow(-z, 5) / 120) / std::exp(1.0), 0.2e-10);
}

TEST(OdePlant, SubstepsShrinkTheErrorAsTheFourthPower) {
  const auto error = [](int substeps) {
    OdePlant plant(first_order(0.05, substeps), {}, 0.02);
    plant.reset();
    double worst = 0.0;
    for (int k = 0; k < 50; ++k) {
      plant.observe();
      worst = std::max(worst, std::abs(plant.outputs()[0] - (1.0 - std::exp(-k * 0.02 / 0.05))));
      plant.set_input(0, 1.0);
      plant.step();
    }
    return worst;
  };
  const double ratio = error(1) / error(2);
  EXPECT_GT(ratio, 12.0);  // 2^4 = 16 in the limit
  EXPECT_LT(ratio, 20.0);
}

TEST(OdePlant, AgreesWithTheExactLinearPlant) {
  // A damped oscillator both ways: x'' = -4 x - 0.4 x' + u.
  OdeModel m;
  m.states = {"x", "v"};
  m.inputs = {"u"};
  m.derivatives = {"v", "-4*x - 0.4*v + u"};
  m.substeps = 2;
  const double T = 0.01;
  OdePlant ode(m, {}, T);
  Eigen::MatrixXd A(2, 2), B(2, 1), C(2, 2), D = Eigen::MatrixXd::Zero(2, 1);
  A << 0, 1, -4, -0.4;
  B << 0, 1;
  C.setIdentity();
  StateSpacePlant exact({A, B, C, D}, default_signature(2, 1, 2), {}, T);
  ode.reset();
  exact.reset();
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    ode.observe();
    exact.observe();
    worst = std::max(worst, (ode.outputs() - exact.outputs()).cwiseAbs().maxCoeff());
    const double u = std::sin(0.01 * k) > 0 ? 1.0 : -1.0;  // a square wave, held per period
    ode.set_input(0, u);
    exact.set_input(0, u);
    ode.step();
    exact.step();
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(OdePlant, PendulumConservesEnergy) {
  OdeModel m;
  m.states = {"theta", "omega"};
  m.inputs = {"torque"};
  m.parameters = {{"g", 9.81, 0}, {"l", 0.5, 0}};
  m.derivatives = {"omega", "-g / l * sin(theta) + torque"};
  OdePlant plant(m, {}, 0.01);
  StateVector x0(2);
  x0 << 1.0, 0.0;
  plant.reset(x0);
  const auto energy = [](const StateVector& x) { return 0.5 * 0.5 * x[1] * x[1] + 9.81 * (1.0 - std::cos(x[0])); };
  const double e0 = energy(plant.state());
  for (int k = 0; k < 1000; ++k) plant.step();  // 10 s, about 7 swings
  EXPECT_NEAR(energy(plant.state()) / e0, 1.0, 1e-6);
}

TEST(OdePlant, DefinitionsOutputsAndTime) {
  OdeModel m;
  m.states = {"x"};
  m.inputs = {"u"};
  m.definitions = {{"w", "2 * _pi"}};
  m.derivatives = {"w * cos(w * t)"};  // x = sin(2 pi t)
  m.outputs = {{"doubled", "2 * x + u"}};
  const double T = 0.001;
  OdePlant plant(m, {}, T);
  plant.reset();
  for (int k = 0; k < 125; ++k) {
    plant.set_input(0, 0.25);
    plant.step();
  }
  plant.observe();
  EXPECT_NEAR(plant.outputs()[0], 2.0 * std::sin(2 * M_PI * 0.125) + 0.25, 1e-11);
  EXPECT_EQ(plant.signature().outputs, std::vector<std::string>{"doubled"});
}

TEST(OdePlant, ClampHoldsAnEmptyTankAtZero) {
  OdeModel m;
  m.states = {"h"};
  m.inputs = {"q"};
  m.derivatives = {"q - 0.5 * sqrt(max(h, 0))"};
  m.clamps = {{0, 0.0, std::numeric_limits<double>::infinity()}};
  OdePlant plant(m, PlantOptions{.initial_state = {0.04}}, 0.1);
  plant.reset();
  double minimum = 1.0;
  for (int k = 0; k < 200; ++k) {
    plant.set_input(0, 0.0);
    plant.step();
    minimum = std::min(minimum, plant.state()[0]);
  }
  EXPECT_EQ(minimum, 0.0);
  EXPECT_EQ(plant.state()[0], 0.0);
}

TEST(OdePlant, ParametersArePerturbedPerVariant) {
  OdeModel m = first_order(0.5, 1);
  m.parameters[0].relative_sigma = 0.1;
  const auto final_value = [&](const Variant& v) {
    OdePlant plant(m, {}, 0.01, v);
    plant.reset();
    for (int k = 0; k < 30; ++k) {
      plant.set_input(0, 1.0);
      plant.step();
    }
    return plant.state()[0];
  };
  const double nominal = final_value(Variant::nominal());
  EXPECT_NEAR(nominal, 1.0 - std::exp(-0.3 / 0.5), 1e-9);
  const double a = final_value(Variant::trial(7, 3)), b = final_value(Variant::trial(7, 3)), c = final_value(Variant::trial(7, 4));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, nominal);
  EXPECT_NE(a, c);
  // The tau of variant (7, 3): y = 1 - e^{-0.3 / tau}, solved back, lies within 3 sigma.
  const double tau = -0.3 / std::log(1.0 - a);
  EXPECT_GT(tau, 0.5 * 0.7);
  EXPECT_LT(tau, 0.5 * 1.3);
  const std::vector<double> drawn = parameter_values(m.parameters, Variant::trial(7, 3));
  EXPECT_NEAR(tau, drawn[0], 1e-6);
}

TEST(OdeFunctions, ErrorsNameTheExpressionAndThePosition) {
  OdeModel m = first_order(0.5, 1);
  m.derivatives = {"(u - y) / tua"};
  try {
    OdeFunctions f(m);
    FAIL() << "no error";
  } catch (const ModelExpressionError& e) {
    EXPECT_EQ(e.position(), 10);
    EXPECT_EQ(e.site().part, ExpressionSite::Part::kDerivative);
    EXPECT_EQ(std::string(e.what()),
              "unknown name 'tua'; expected a function, a number or one of: state y, input u, parameter tau, time t");
  }
  m.derivatives = {"(u - y) / (tau"};
  try {
    OdeFunctions f(m);
    FAIL() << "no error";
  } catch (const ModelExpressionError& e) {
    EXPECT_EQ(std::string(e.what()), "Missing parenthesis");
  }
  m.derivatives = {"y = 2"};
  try {
    OdeFunctions f(m);
    FAIL() << "no error";
  } catch (const ModelExpressionError& e) {
    EXPECT_EQ(e.position(), 2);
  }
}

}  // namespace
}  // namespace flcgen::sim
