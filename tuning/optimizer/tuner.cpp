#include "optimizer/tuner.hpp"

#include <chrono>
#include <cmath>

#include <nlopt.hpp>

namespace flcgen {
namespace {

nlopt::algorithm algorithm_by_name(const std::string& name) {
  if (name == "GN_CRS2_LM") return nlopt::GN_CRS2_LM;
  if (name == "GN_ISRES") return nlopt::GN_ISRES;
  if (name == "GN_DIRECT_L") return nlopt::GN_DIRECT_L;
  if (name == "GN_MLSL_LDS") return nlopt::GN_MLSL_LDS;
  if (name == "LN_BOBYQA") return nlopt::LN_BOBYQA;
  if (name == "LN_SBPLX") return nlopt::LN_SBPLX;
  if (name == "LN_COBYLA") return nlopt::LN_COBYLA;
  if (name == "LN_NELDERMEAD") return nlopt::LN_NELDERMEAD;
  throw std::invalid_argument("unknown NLopt algorithm '" + name + "'");
}

bool is_global(const std::string& name) { return name.rfind("GN_", 0) == 0; }

// Everything the NLopt callback needs; NLopt's C++ API passes it as void*.
struct Search {
  const TuningBox& box;
  const std::function<double(const std::vector<double>&)>& objective;
  const TunerOptions& options;
  TunerResult& result;
  std::chrono::steady_clock::time_point deadline;
  bool has_deadline;
  int budget;  // evaluations this stage may still use
  bool out_of_time = false, interrupted = false;

  double evaluate(const std::vector<double>& x) {
    // The spec as written (evaluation 1) always runs: it is called outside NLopt, where a
    // forced_stop would escape, and without it there is no best point to write out.
    const bool first = result.evaluations == 0;
    if (!first && options.stop_requested && options.stop_requested->load()) {
      interrupted = true;
      throw nlopt::forced_stop();
    }
    if (budget <= 0) throw nlopt::forced_stop();
    if (!first && has_deadline && std::chrono::steady_clock::now() >= deadline) {
      out_of_time = true;
      throw nlopt::forced_stop();
    }
    --budget;
    const double value = objective(x);
    ++result.evaluations;
    if (result.history.empty() || value < result.best_value) {
      result.best_value = value;
      result.best_x = x;
      result.history.emplace_back(result.evaluations, value);
    }
    if (options.on_evaluation) options.on_evaluation(result.evaluations, result.best_value);
    return value;
  }

  static double callback(const std::vector<double>& x, std::vector<double>& /*gradient*/, void* data) {
    return static_cast<Search*>(data)->evaluate(x);
  }
};

void run_stage(Search& search, const std::string& name, const std::vector<double>& start, int evals,
               const std::string& local_name) {
  const TuningBox& box = search.box;
  nlopt::opt opt(algorithm_by_name(name), static_cast<unsigned>(box.lower.size()));
  std::vector<double> lower = box.lower, upper = box.upper;
  if (name == "GN_MLSL_LDS") {
    // MLSL hands its local optimiser points that rounding can put an ulp outside the box, which
    // NLopt then rejects; a box wider by 1e-9 of each side absorbs that, and decode() clamps.
    for (size_t k = 0; k < lower.size(); ++k) {
      const double margin = 1e-9 * (upper[k] - lower[k]);
      lower[k] -= margin;
      upper[k] += margin;
    }
  }
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective(&Search::callback, &search);
  opt.set_maxeval(evals + 1);  // our own budget stops first, so the stop reason is ours
  if (!is_global(name)) {
    opt.set_xtol_rel(1e-6);
    std::vector<double> step;
    for (size_t k = 0; k < box.lower.size(); ++k) step.push_back(0.1 * (box.upper[k] - box.lower[k]));
    opt.set_initial_step(step);
  }
  if (name == "GN_MLSL_LDS") {
    nlopt::opt local(algorithm_by_name(local_name.empty() ? "LN_BOBYQA" : local_name), static_cast<unsigned>(box.lower.size()));
    local.set_xtol_rel(1e-4);
    opt.set_local_optimizer(local);
  }
  search.budget = evals;
  std::vector<double> x = start;
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const nlopt::forced_stop&) {
  } catch (const nlopt::roundoff_limited&) {
  }
}

}  // namespace

TunerResult run_tuner(const ParameterCoding& coding, const Objective& objective, const TunerOptions& options) {
  const TuningBox box{coding.lower_bounds(), coding.upper_bounds(), coding.initial()};
  return run_tuner(box, [&](const std::vector<double>& x) { return objective.evaluate(coding.decode(x)).value; }, options);
}

TunerResult run_tuner(const TuningBox& box, const std::function<double(const std::vector<double>&)>& objective,
                      const TunerOptions& options) {
  TunerResult result;
  nlopt::srand(options.seed);
  const size_t plus = options.algorithm.find('+');
  const std::string first = options.algorithm.substr(0, plus);
  const std::string second = plus == std::string::npos ? "" : options.algorithm.substr(plus + 1);

  const auto start_time = std::chrono::steady_clock::now();
  Search search{box, objective, options, result, {}, options.max_time_s > 0, 0};
  search.deadline = start_time + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(options.max_time_s));

  // The spec as written is evaluation 1, so the result is never worse than the starting point.
  const std::vector<double>& initial = box.initial;
  search.budget = 1;
  result.initial_value = search.evaluate(initial);

  const int remaining = options.max_evals - 1;
  const int local_evals = second.empty() ? 0 : static_cast<int>(std::lround(remaining * options.local_fraction));
  run_stage(search, first, initial, remaining - local_evals, second);
  if (!second.empty() && !search.interrupted && !search.out_of_time) {
    const std::vector<double> from = result.best_x;
    run_stage(search, second, from, options.max_evals - result.evaluations, "");
  }
  result.stopped_by = search.interrupted ? "interrupted"
                      : search.out_of_time ? "max_time"
                      : result.evaluations >= options.max_evals ? "max_evals"
                                                                : "converged";
  return result;
}

}  // namespace flcgen
