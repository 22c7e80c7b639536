// kazeslam eval: ATE (SE(3) and Sim(3) alignment) and RPE of an estimated trajectory against ground truth.
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "commands.hpp"
#include "kazeslam/eval/ate.hpp"
#include "trajectory_plot.hpp"

namespace kazeslam::cli {

namespace {

struct EvalArgs {
  std::string ground_truth;
  std::string estimate;
  eval::EvaluationOptions options;
  bool json = false;
  std::string plot_png;
};

using StatisticField = double eval::ErrorStatistics::*;
const std::pair<const char*, StatisticField> kStatistics[] = {
    {"rmse", &eval::ErrorStatistics::rmse}, {"mean", &eval::ErrorStatistics::mean},
    {"median", &eval::ErrorStatistics::median}, {"std", &eval::ErrorStatistics::std},
    {"min", &eval::ErrorStatistics::min}, {"max", &eval::ErrorStatistics::max},
};

// `"rmse":..,"mean":..,...,"max":..` without the braces.
std::string statistics_members(const eval::ErrorStatistics& s) {
  std::ostringstream out;
  out << std::setprecision(10);
  for (const auto& [name, field] : kStatistics) {
    out << (field == kStatistics[0].second ? "" : ",") << '"' << name << "\":" << s.*field;
  }
  return out.str();
}

std::string statistics_json(const eval::ErrorStatistics& s) { return '{' + statistics_members(s) + '}'; }

std::string ate_json(const eval::AteStatistics& s) {
  std::ostringstream scale;
  scale << std::setprecision(10) << s.scale;
  return '{' + statistics_members(s) + ",\"scale\":" + scale.str() + '}';
}

void print_json(const EvalArgs& args, const eval::Evaluation& result) {
  std::cout << "{\"pairs\":" << result.pairs.size()
            << ",\"se3\":" << ate_json(result.se3.statistics) << ",\"sim3\":" << ate_json(result.sim3.statistics)
            << ",\"rpe\":";
  if (result.rpe) {
    std::cout << "{\"pairs\":" << result.rpe->pairs
              << ",\"sim3_scaled\":" << (args.options.rpe_with_sim3_scale ? "true" : "false")
              << ",\"translation\":" << statistics_json(result.rpe->translation)
              << ",\"rotation_deg\":" << statistics_json(result.rpe->rotation_deg) << '}';
  } else {
    std::cout << "null";
  }
  std::cout << "}\n";
}

void print_table(const EvalArgs& args, const eval::Trajectory& ground_truth, const eval::Trajectory& estimate,
                 const eval::Evaluation& result) {
  std::cout << "ground truth: " << args.ground_truth << " (" << ground_truth.size() << " poses)\n"
            << "estimate:     " << args.estimate << " (" << estimate.size() << " poses)\n"
            << result.pairs.size() << " associated pairs (max difference " << args.options.association.max_difference
            << " s, offset " << args.options.association.offset << " s)\n\n"
            << std::fixed << std::setprecision(6) << std::left << std::setw(10) << "ATE [m]" << std::right
            << std::setw(12) << "SE(3)" << std::setw(12) << "Sim(3)" << '\n';
  for (const auto& [name, field] : kStatistics) {
    std::cout << std::left << std::setw(10) << name << std::right << std::setw(12) << result.se3.statistics.*field
              << std::setw(12) << result.sim3.statistics.*field << '\n';
  }
  // Significant digits: a Sim(3) scale can be anything from 1e-300 to 1e300.
  std::cout << std::left << std::setw(10) << "scale" << std::right << std::defaultfloat << std::setprecision(7)
            << std::setw(12) << result.se3.statistics.scale << std::setw(12) << result.sim3.statistics.scale
            << std::fixed << std::setprecision(6) << "\n\n";
  if (!result.rpe) {
    std::cout << "RPE: no pose pairs " << args.options.rpe_delta << " s apart\n";
    return;
  }
  const eval::RpeStatistics& rpe = *result.rpe;
  std::cout << "RPE per " << std::defaultfloat << args.options.rpe_delta << " s (" << rpe.pairs << " pairs, "
            << (args.options.rpe_with_sim3_scale ? "estimate scaled by Sim(3)" : "estimate unscaled")
            << "): translation rmse " << std::fixed
            << std::setprecision(6) << rpe.translation.rmse << " m, mean " << rpe.translation.mean << " m, max "
            << rpe.translation.max << " m; rotation rmse " << std::setprecision(4) << rpe.rotation_deg.rmse
            << " deg, mean " << rpe.rotation_deg.mean << " deg, max " << rpe.rotation_deg.max << " deg\n";
}

eval::Trajectory read_non_empty(const std::string& path, const char* role) {
  eval::Trajectory trajectory = eval::read_tum_trajectory(path);
  if (trajectory.empty()) throw std::runtime_error(std::string(role) + " file " + path + " holds no poses");
  return trajectory;
}

void run(const EvalArgs& args) {
  const eval::Trajectory ground_truth = read_non_empty(args.ground_truth, "ground-truth");
  const eval::Trajectory estimate = read_non_empty(args.estimate, "estimate");
  eval::Evaluation result;
  try {
    result = eval::evaluate(ground_truth, estimate, args.options);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("cannot evaluate " + args.estimate + " against " + args.ground_truth + ": " + e.what());
  }
  if (!args.plot_png.empty()) plot_trajectory_errors(args.plot_png, ground_truth, estimate, result);
  if (args.json) {
    print_json(args, result);
    return;
  }
  print_table(args, ground_truth, estimate, result);
  if (!args.plot_png.empty()) std::cout << "plot written to " << args.plot_png << "\n";
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand("eval", "Absolute trajectory error (SE(3), Sim(3)) and RPE per second, "
                                             "as TUM's evaluate_ate.py / evaluate_rpe.py");
  cmd->add_option("ground_truth", args->ground_truth, "Ground-truth trajectory (TUM format)")->required();
  cmd->add_option("estimate", args->estimate, "Estimated trajectory (TUM format)")->required();
  cmd->add_option("--max-difference", args->options.association.max_difference,
                  "Largest stamp difference of an associated pair, in seconds")
      ->capture_default_str();
  cmd->add_option("--offset", args->options.association.offset,
                  "Seconds added to the estimate's stamps before association")
      ->capture_default_str();
  cmd->add_flag("--rpe-sim3-scale", args->options.rpe_with_sim3_scale,
                "Scale the estimate's motion by the Sim(3) scale for the RPE (monocular estimates)");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->add_option("--plot", args->plot_png, "Write a PNG: top view coloured by Sim(3) error, error over time");
  cmd->callback([args] { run(*args); });
}

}  // namespace kazeslam::cli
