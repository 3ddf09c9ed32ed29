// The `plant:` section of a spec (docs/plants.md), read with the strict YAML reader: every
// mistake is a SpecError at file:line:col, an expression's at the column of the offending
// character.
#pragma once

#include "common/yaml_reader.hpp"
#include "plant/plant_description.hpp"

namespace flcgen::sim {

// Reads and checks everything that does not depend on the control period: names, sizes and
// dimensions, expressions (syntax and names), that the nominal model is finite, a transfer
// function is proper, limits are ordered. Call check_plant(description, period) once the period
// is known for the rest (a zero-order hold that overflows).
PlantDescription parse_plant(const YamlValue& value);

}  // namespace flcgen::sim
