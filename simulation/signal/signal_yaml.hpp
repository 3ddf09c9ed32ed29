// Signals and disturbances in a spec (docs/plants.md), read with the strict YAML reader.
#pragma once

#include <string>
#include <vector>

#include "common/yaml_reader.hpp"
#include "loop/closed_loop.hpp"
#include "signal/signal.hpp"

namespace flcgen::sim {

// A number (a constant), a mapping with a `type` (constant, step, ramp, sine, piecewise_linear,
// csv, noise), or a list of those, summed. A csv file's path is relative to the YAML file's
// folder; its errors are located in the CSV file. `allow_noise` is false for references.
Signal parse_signal(const YamlValue& value, bool allow_noise = true);

// A list of {input: NAME | output: NAME, signal: SIGNAL}, the names the plant's.
std::vector<Disturbance> parse_disturbances(const YamlValue& value, const PlantSignature& signature);

// The time and value columns of a CSV file as a piecewise-linear table. Columns are named by the
// header (the first line, when it is not all numbers) or numbered from 0. Lines that are empty
// or start with '#' are skipped. Errors are SpecErrors at csv_path:line:col.
std::vector<SignalPoint> read_csv_table(const std::string& csv_path, const std::string& time_column,
                                        const std::string& value_column);

}  // namespace flcgen::sim
