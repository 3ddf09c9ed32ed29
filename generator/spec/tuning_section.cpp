#include "spec/tuning_section.hpp"

#include <algorithm>

#include "common/number_format.hpp"
#include "common/yaml_reader.hpp"

namespace flcgen {

const std::vector<std::string>& global_algorithms() {
  static const std::vector<std::string> names = {"GN_CRS2_LM", "GN_ISRES", "GN_DIRECT_L", "GN_MLSL_LDS"};
  return names;
}

const std::vector<std::string>& local_algorithms() {
  static const std::vector<std::string> names = {"LN_BOBYQA", "LN_SBPLX", "LN_COBYLA", "LN_NELDERMEAD"};
  return names;
}

namespace {

bool known(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

Bounds parse_bounds(const YamlValue& value) {
  const std::vector<double> ends = value.numbers(2);
  if (ends[0] < 0.0 || ends[1] < ends[0])
    value.fail("expected [min, max] with 0 <= min <= max, got [" + format_number(ends[0]) + ", " +
               format_number(ends[1]) + "]");
  return {ends[0], ends[1]};
}

double number_in(const YamlValue& value, double lo, double hi) {
  const double v = value.as_number();
  if (v < lo || v > hi)
    value.fail("expected a number from " + format_number(lo) + " to " + format_number(hi) + ", got " + format_number(v));
  return v;
}

}  // namespace

TuningSection parse_tuning_section(const YamlValue& value) {
  const MapReader reader(value, {"breakpoints", "output", "lookahead_distance_m", "lookahead_time_s",
                                 "lookahead_time_slope_s_per_mps", "min_gap",
                                 "gap_ratio", "objective", "algorithm", "max_evals", "max_time_s", "local_fraction",
                                 "seed"});
  TuningSection t;
  t.where = value.where();
  if (auto breakpoints = reader.optional("breakpoints")) {
    for (const auto& [name, options] : named_entries(*breakpoints)) {
      FreeBreakpoints free;
      free.input = name.as_identifier();
      free.where = name.where();
      if (!options.node().IsNull()) {
        const MapReader o(options, {"symmetric"});
        if (auto s = o.optional("symmetric")) free.symmetric = s->as_bool();
      }
      t.breakpoints.push_back(free);
    }
  }
  if (auto output = reader.optional("output")) {
    FreeOutput free;
    free.where = output->node().IsNull() ? value.where() : output->where();
    if (!output->node().IsNull()) {
      const MapReader o(*output, {"symmetric", "scale"});
      if (auto s = o.optional("symmetric")) free.symmetric = s->as_bool();
      if (auto s = o.optional("scale")) {
        const std::vector<double> scale = s->numbers(2);
        if (!(scale[0] > 0.0 && scale[0] <= scale[1] && scale[1] <= 1.0))
          s->fail("expected [min, max] with 0 < min <= max <= 1");
        free.min_scale = scale[0];
        free.max_scale = scale[1];
      }
    }
    t.output = free;
  }
  for (const char* key : {"lookahead_distance_m", "lookahead_time_s", "lookahead_time_slope_s_per_mps"})
    if (auto v = reader.optional(key)) t.guidance.emplace_back(key, parse_bounds(*v));
  if (auto v = reader.optional("min_gap")) t.min_gap = number_in(*v, 0.0, 0.2);
  if (auto v = reader.optional("gap_ratio")) t.gap_ratio = number_in(*v, 1.0, 1000.0);
  if (auto objective = reader.optional("objective")) {
    const MapReader o(*objective, {"speeds_mps", "plant", "trials", "combine", "weights"});
    if (auto v = o.optional("speeds_mps")) {
      t.speeds_mps = v->numbers();
      if (t.speeds_mps.empty()) v->fail("expected at least one speed");
      for (double s : t.speeds_mps)
        if (!(s > 0.0)) v->fail("expected positive speeds, got " + format_number(s));
    }
    if (auto v = o.optional("plant")) t.plant = v->as_choice({"ideal", "realistic"});
    if (auto v = o.optional("trials")) {
      t.trials = v->as_integer();
      if (t.trials < 1 || t.trials > 1000) v->fail("expected an integer from 1 to 1000");
    }
    if (auto v = o.optional("combine"))
      t.combine = v->as_choice({"weighted_sum", "minimax"}) == "minimax" ? ObjectiveCombination::kMinimax
                                                                          : ObjectiveCombination::kWeightedSum;
    if (auto weights = o.optional("weights")) {
      const MapReader w(*weights, {"x", "y", "v", "omega"});
      if (auto v = w.optional("x")) t.weight_x = number_in(*v, 0.0, 1e6);
      if (auto v = w.optional("y")) t.weight_y = number_in(*v, 0.0, 1e6);
      if (auto v = w.optional("v")) t.weight_v = number_in(*v, 0.0, 1e6);
      if (auto v = w.optional("omega")) t.weight_omega = number_in(*v, 0.0, 1e6);
      if (t.weight_x + t.weight_y + t.weight_v + t.weight_omega <= 0.0) weights->fail("expected a positive weight");
    }
  }
  if (auto v = reader.optional("algorithm")) {
    t.algorithm = v->as_string();
    const size_t plus = t.algorithm.find('+');
    const std::string first = t.algorithm.substr(0, plus);
    const std::string second = plus == std::string::npos ? "" : t.algorithm.substr(plus + 1);
    const bool ok = plus == std::string::npos ? known(global_algorithms(), first) || known(local_algorithms(), first)
                                              : known(global_algorithms(), first) && known(local_algorithms(), second);
    if (!ok)
      v->fail("expected GLOBAL, LOCAL or GLOBAL+LOCAL with GLOBAL one of " + joined(global_algorithms()) +
              " and LOCAL one of " + joined(local_algorithms()) + ", got '" + t.algorithm + "'");
  }
  if (auto v = reader.optional("max_evals")) {
    t.max_evals = v->as_integer();
    if (t.max_evals < 1) v->fail("expected a positive integer");
  }
  if (auto v = reader.optional("max_time_s")) t.max_time_s = number_in(*v, 0.0, 1e7);
  if (auto v = reader.optional("local_fraction")) t.local_fraction = number_in(*v, 0.0, 1.0);
  if (auto v = reader.optional("seed")) {
    const int seed = v->as_integer();
    if (seed < 0) v->fail("expected a non-negative integer");
    t.seed = static_cast<unsigned>(seed);
  }
  return t;
}

}  // namespace flcgen
