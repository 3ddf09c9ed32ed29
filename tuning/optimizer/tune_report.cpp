#include "optimizer/tune_report.hpp"

#include <cstdio>
#include <set>
#include <sstream>

#include "common/atomic_file.hpp"
#include "common/number_format.hpp"
#include "fuzzy/engine.hpp"
#include "simulator/experiment.hpp"
#include "simulator/plots.hpp"
#include "simulator/report.hpp"

namespace flcgen {
namespace {

constexpr int kRealisticTrials = 30;

nlohmann::ordered_json controller_values(const Spec& spec) {
  nlohmann::ordered_json out;
  for (const InputVariable& input : spec.inputs) {
    std::set<double> points;  // of the piecewise-linear terms: a smooth term's parameters are not moved
    for (const Term& term : input.terms)
      if (term.piecewise_linear()) points.insert(term.points.begin(), term.points.begin() + term.point_count());
    out[input.name + ".breakpoints"] = std::vector<double>(points.begin(), points.end());
  }
  if (spec.outputs[0].is_constant_sugeno()) {
    nlohmann::ordered_json constants;
    for (const OutputTerm& term : spec.outputs[0].terms) constants[term.name] = term.value;
    out[spec.outputs[0].name + ".constants"] = constants;
  }
  for (const GuidanceField& field : kGuidanceFields) out[field.key] = spec.guidance.*field.member;
  return out;
}

nlohmann::ordered_json cell_json(const ObjectiveCell* cell) {
  if (!cell) return nullptr;
  return {{"scenario", cell->scenario}, {"speed_mps", cell->speed_mps}, {"metric", cell->metric},
          {"rmse", cell->value},        {"paper", cell->paper},         {"ratio", cell->ratio()}};
}

nlohmann::ordered_json tables(const Spec& spec, const Scenario& scenario, const std::vector<double>& speeds, unsigned seed,
                              int threads) {
  const Engine engine(spec);
  const auto controller = [&engine](const double* x) { return engine.evaluate(x); };
  nlohmann::ordered_json out;
  for (PlantKind plant : {PlantKind::kIdeal, PlantKind::kRealistic}) {
    ExperimentOptions options;
    options.speeds_mps = speeds;
    options.plant = plant;
    options.trials = plant == PlantKind::kIdeal ? 1 : kRealisticTrials;
    options.seed = seed;
    options.threads = threads;
    const auto results = run_experiment(spec, controller, scenario.path, options);
    const ExperimentHeader header{spec.name, scenario.name, scenario.path.length_m(), plant, options.trials, seed};
    out[plant_name(plant)] = table3_json(header, results);
  }
  return out;
}

nlohmann::ordered_json before_after(const TuneReportInputs& in, const std::vector<Scenario>& scenarios,
                                    const std::vector<std::string>& paths) {
  const TuningSection& tuning = *in.original.tuning;
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (size_t i = 0; i < scenarios.size(); ++i)
    out.push_back({{"scenario", scenarios[i].name},
                   {"file", i < paths.size() ? paths[i] : ""},
                   {"before", tables(in.original, scenarios[i], tuning.speeds_mps, tuning.seed, in.threads)},
                   {"after", tables(in.tuned, scenarios[i], tuning.speeds_mps, tuning.seed, in.threads)}});
  return out;
}

long steps_per_evaluation(const TuningSection& tuning, const std::vector<Scenario>& scenarios, double period) {
  long steps = 0;
  for (const Scenario& scenario : scenarios)
    for (double speed : tuning.speeds_mps)
      steps += tuning.trials * static_cast<long>(std::ceil(scenario.path.length_m() / (speed * period) - 1e-9));
  return steps;
}

}  // namespace

nlohmann::ordered_json make_tune_report(const TuneReportInputs& in) {
  const TuningSection& tuning = *in.original.tuning;
  const ObjectiveResult before = in.objective.evaluate(in.original);
  const ObjectiveResult after = in.objective.evaluate(in.tuned);

  nlohmann::ordered_json report;
  report["flcgen_version"] = FLCGEN_VERSION;
  report["spec"] = in.spec_path;
  report["spec_sha256"] = in.spec_sha256;
  report["scenarios"] = in.scenario_paths;
  report["validation_scenarios"] = in.validation_paths;
  report["algorithm"] = tuning.algorithm;
  report["seed"] = tuning.seed;
  report["max_evals"] = tuning.max_evals;
  report["evaluations"] = in.result.evaluations;
  report["stopped_by"] = in.result.stopped_by;
  report["steps_per_evaluation"] = steps_per_evaluation(tuning, in.objective.scenarios(), in.original.control_period_s);

  nlohmann::ordered_json objective;
  objective["combine"] = tuning.combine == ObjectiveCombination::kMinimax ? "minimax" : "weighted_sum";
  objective["weights"] = {{"x", tuning.weight_x}, {"y", tuning.weight_y}, {"v", tuning.weight_v}, {"omega", tuning.weight_omega}};
  objective["speeds_mps"] = tuning.speeds_mps;
  objective["plant"] = tuning.plant;
  objective["trials"] = tuning.trials;
  objective["before"] = before.value;
  objective["after"] = after.value;
  objective["worst_cell_before"] = cell_json(before.worst());
  objective["worst_cell_after"] = cell_json(after.worst());
  nlohmann::ordered_json cells = nlohmann::ordered_json::array();
  for (size_t i = 0; i < after.cells.size(); ++i)
    cells.push_back({{"scenario", after.cells[i].scenario},
                     {"speed_mps", after.cells[i].speed_mps},
                     {"metric", after.cells[i].metric},
                     {"paper", after.cells[i].paper},
                     {"weight", after.cells[i].weight},
                     {"ratio_before", before.cells[i].ratio()},
                     {"ratio_after", after.cells[i].ratio()}});
  objective["cells"] = cells;
  report["objective"] = objective;

  nlohmann::ordered_json parameters = nlohmann::ordered_json::array();
  for (size_t k = 0; k < in.coding.size(); ++k) {
    const ParameterInfo& p = in.coding.parameters()[k];
    parameters.push_back({{"name", p.name}, {"lower", p.lower}, {"upper", p.upper}, {"before", p.initial},
                          {"after", in.result.best_x[k]}});
  }
  report["parameters"] = parameters;
  report["controller_before"] = controller_values(in.original);
  report["controller_after"] = controller_values(in.tuned);
  report["table3"] = before_after(in, in.objective.scenarios(), in.scenario_paths);
  report["validation"] = before_after(in, in.validation, in.validation_paths);
  if (!in.validation.empty()) {
    // The tuning objective on the scenarios tuning never saw: over-fitting shows as a rise.
    const Objective unseen(tuning, in.validation, in.threads);
    const ObjectiveResult unseen_before = unseen.evaluate(in.original), unseen_after = unseen.evaluate(in.tuned);
    report["validation_objective"] = {{"before", unseen_before.value},
                                      {"after", unseen_after.value},
                                      {"worst_cell_before", cell_json(unseen_before.worst())},
                                      {"worst_cell_after", cell_json(unseen_after.worst())}};
  }
  nlohmann::ordered_json history = nlohmann::ordered_json::array();
  for (const auto& [evaluation, value] : in.result.history) history.push_back({evaluation, value});
  report["history"] = history;
  return report;
}

std::string format_tune_summary(const nlohmann::ordered_json& report) {
  std::ostringstream out;
  const auto& objective = report["objective"];
  out << "objective (" << objective["combine"].get<std::string>() << ", 1.0 = the paper's Table 3): "
      << format_fixed(objective["before"].get<double>(), 4) << " -> " << format_fixed(objective["after"].get<double>(), 4)
      << " after " << report["evaluations"].get<int>() << " evaluations (" << report["stopped_by"].get<std::string>()
      << ")\n";
  const auto worst = [&](const char* key) {
    const auto& cell = objective[key];
    if (cell.is_null()) return std::string("-");
    return cell["metric"].get<std::string>() + " at " + format_number(cell["speed_mps"].get<double>()) + " m/s on " +
           cell["scenario"].get<std::string>() + ": " + format_fixed(cell["ratio"].get<double>(), 3) + " x paper";
  };
  out << "worst cell: " << worst("worst_cell_before") << " -> " << worst("worst_cell_after") << "\n";
  if (report.contains("validation_objective")) {
    const auto& unseen = report["validation_objective"];
    out << "validation objective (scenarios not tuned on): " << format_fixed(unseen["before"].get<double>(), 4) << " -> "
        << format_fixed(unseen["after"].get<double>(), 4) << "\n";
  }
  const auto table = [&](const nlohmann::ordered_json& entries, const char* title) {
    for (const auto& entry : entries) {
      out << "\n" << title << " " << entry["scenario"].get<std::string>() << " (ideal plant), before -> after:\n";
      const auto& b = entry["before"]["ideal"]["speeds"];
      const auto& a = entry["after"]["ideal"]["speeds"];
      for (size_t i = 0; i < a.size(); ++i) {
        char line[256];
        std::snprintf(line, sizeof line,
                      "  v = %.1f m/s: x %.4f -> %.4f m, y %.4f -> %.4f m, omega %.4f -> %.4f rad/s\n",
                      a[i]["speed_mps"].get<double>(), b[i]["rmse_x_m"].get<double>(), a[i]["rmse_x_m"].get<double>(),
                      b[i]["rmse_y_m"].get<double>(), a[i]["rmse_y_m"].get<double>(),
                      b[i]["rmse_omega_radps"].get<double>(), a[i]["rmse_omega_radps"].get<double>());
        out << line;
      }
    }
  };
  table(report["table3"], "tuned on");
  table(report["validation"], "validation");
  return out.str();
}

void write_tune_plots(const std::string& dir, const TuneReportInputs& in) {
  const std::string data_dir = dir + "/gnuplot";
  ensure_directory(data_dir);
  std::vector<std::string> figures;
  std::string script = "set terminal pngcairo size 1000,650 font 'sans,11'\nset grid\nset key outside right\n";

  std::string history;
  for (const auto& [evaluation, value] : in.result.history)
    history += std::to_string(evaluation) + " " + format_number(value) + "\n";
  history += std::to_string(in.result.evaluations) + " " + format_number(in.result.best_value) + "\n";
  write_file_atomically(data_dir + "/convergence.dat", history);
  figures.push_back("convergence.png");
  script += "set output 'convergence.png'\nset title 'Tuning convergence'\nset xlabel 'evaluation'\n"
            "set ylabel 'best objective (1.0 = paper)'\nplot 'convergence.dat' using 1:2 with steps lw 2 notitle\n";

  for (size_t i = 0; i < in.original.inputs.size(); ++i) {
    const InputVariable& before = in.original.inputs[i];
    const InputVariable& after = in.tuned.inputs[i];
    write_file_atomically(data_dir + "/membership_before_" + before.name + ".dat", membership_data(before, 801));
    write_file_atomically(data_dir + "/membership_after_" + before.name + ".dat", membership_data(after, 801));
    figures.push_back("membership_" + before.name + ".png");
    script += "set output 'membership_" + before.name + ".png'\nset title 'Membership functions of " + before.name +
              ": before (dashed) and after tuning'\nset xlabel '" + before.name + " (" + before.unit +
              ")'\nset ylabel 'degree'\nset yrange [0:1.05]\nplot ";
    for (size_t t = 0; t < before.terms.size(); ++t) {
      const std::string column = std::to_string(t + 2);
      script += (t ? ", " : "") + std::string("'membership_before_") + before.name + ".dat' using 1:" + column +
                " with lines dt 2 lc " + std::to_string(t + 1) + " notitle, 'membership_after_" + before.name +
                ".dat' using 1:" + column + " with lines lw 2 lc " + std::to_string(t + 1) + " title '" +
                before.terms[t].name + "'";
    }
    script += "\nset autoscale y\n";
  }

  if (!in.objective.scenarios().empty()) {
    const Scenario& scenario = in.objective.scenarios().front();
    for (double speed : in.original.tuning->speeds_mps) {
      const std::string tag = "v" + format_fixed(speed, 2);
      for (const auto& [label, spec] : {std::pair<const char*, const Spec*>{"before", &in.original}, {"after", &in.tuned}}) {
        const Engine engine(*spec);
        SimulationOptions options;
        options.speed_mps = speed;
        std::vector<TraceSample> trace;
        simulate(*spec, [&engine](const double* x) { return engine.evaluate(x); }, scenario.path, options, &trace);
        write_file_atomically(data_dir + "/trace_" + label + "_" + tag + ".csv", trace_csv(trace));
      }
      figures.push_back("trajectory_" + tag + ".png");
      script += "set datafile separator ','\nset output 'trajectory_" + tag + ".png'\nset title 'Trajectory at v = " +
                format_number(speed) + " m/s, before and after tuning'\nset xlabel 'x (m)'\nset ylabel 'y (m)'\n"
                "set size ratio -1\nplot 'trace_before_" + tag + ".csv' using 2:3 with lines lw 3 lc rgb '#999999' "
                "title 'reference', 'trace_before_" + tag + ".csv' using 5:6 with lines lc rgb '#2980b9' title 'before', "
                "'trace_after_" + tag + ".csv' using 5:6 with lines lc rgb '#c0392b' title 'after'\n"
                "set size noratio\nset datafile separator whitespace\n";
    }
  }
  script += "unset output\n";
  write_file_atomically(data_dir + "/tune_plots.gp", script);
  run_gnuplot(data_dir, "tune_plots.gp");
  for (const std::string& figure : figures)
    if (std::rename((data_dir + "/" + figure).c_str(), (dir + "/" + figure).c_str()) != 0)
      throw std::runtime_error(dir + "/" + figure + ": cannot move the rendered figure into place");
}

}  // namespace flcgen
