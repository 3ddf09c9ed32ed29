// A plant as a spec describes it, before it is instantiated for a control period and a variant.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "plant/differential_drive.hpp"
#include "plant/ode.hpp"
#include "plant/parameters.hpp"
#include "plant/plant.hpp"
#include "spec/source_location.hpp"

namespace flcgen::sim {

// A number, or an expression of the plant's parameters (evaluated for each variant).
struct ParametricValue {
  double number = 0.0;
  std::string expression;  // empty: the number
  SourceLocation where;
  int expression_column = 0;  // where the expression's text starts on its line (1-based), 0 if unknown
};
using ParametricMatrix = std::vector<std::vector<ParametricValue>>;

struct PlantDescription {
  enum class Kind { kStateSpace, kTransferFunction, kOde, kDifferentialDrive };
  Kind kind = Kind::kStateSpace;
  SourceLocation where;  // the plant section, for errors found when it is instantiated
  std::vector<Parameter> parameters;
  PlantSignature names;  // state_space and transfer_function; ode and differential_drive name their own
  ParametricMatrix A, B, C, D;  // state_space
  SourceLocation where_a, where_b, where_c, where_d;
  std::vector<ParametricValue> numerator, denominator;  // transfer_function
  SourceLocation where_numerator, where_denominator;
  OdeModel ode;
  DifferentialDriveModel drive;
  PlantOptions options;

  PlantSignature signature() const;
};

const char* plant_kind_name(PlantDescription::Kind kind);

// The plant for one control period and variant. Errors that only the period or the variant's
// parameters reveal (a zero-order hold that overflows, an expression that is not finite for the
// perturbed parameters) are SpecErrors located in the plant section.
std::unique_ptr<Plant> instantiate(const PlantDescription& description, double period_s, const Variant& variant = {});

// Instantiates the nominal plant once, so that a spec loader reports those errors before any
// run: call it when the control period is known.
void check_plant(const PlantDescription& description, double period_s);

}  // namespace flcgen::sim
