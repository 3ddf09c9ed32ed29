// The spec's `tuning:` section: what `flcgen tune` may move, within which bounds, and what it
// minimises. Parsed with the rest of the spec so a typo in it is an error in every command.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "spec/source_location.hpp"

namespace flcgen {

struct FreeBreakpoints {
  std::string input;       // an input's name
  bool symmetric = false;  // breakpoints stay mirror images about the middle of the range
  SourceLocation where;
};

struct FreeOutput {
  bool symmetric = false;            // constants stay mirror images about the middle of the range
  double min_scale = 1.0, max_scale = 1.0;  // the outermost constants may shrink to min_scale x
  SourceLocation where;  // the `output` key's value
};

struct Bounds {
  double min = 0.0, max = 0.0;
};

enum class ObjectiveCombination { kWeightedSum, kMinimax };

struct TuningSection {
  SourceLocation where;
  std::vector<FreeBreakpoints> breakpoints;
  std::optional<FreeOutput> output;
  // Free guidance fields (by their key in kGuidanceFields) with their bounds.
  std::vector<std::pair<std::string, Bounds>> guidance;
  double min_gap = 0.02;   // neighbouring distinct breakpoints stay this fraction of the range apart
  double gap_ratio = 8.0;  // each gap may grow or shrink by this factor relative to the others

  std::vector<double> speeds_mps = {0.3, 0.6, 1.2};
  std::string plant = "ideal";
  int trials = 1;
  ObjectiveCombination combine = ObjectiveCombination::kWeightedSum;
  double weight_x = 1.0, weight_y = 1.0, weight_v = 0.0, weight_omega = 1.0;

  std::string algorithm = "GN_ISRES+LN_SBPLX";  // global stage, then local polish (docs/tuning.md)
  int max_evals = 3000;
  double max_time_s = 0.0;  // 0: no wall-time limit
  double local_fraction = 0.3;  // share of max_evals given to the local stage
  unsigned seed = 1;
};

class YamlValue;
TuningSection parse_tuning_section(const YamlValue& value);

// Every NLopt algorithm name the tuner accepts, by stage.
const std::vector<std::string>& global_algorithms();
const std::vector<std::string>& local_algorithms();

}  // namespace flcgen
