// The picture of a trajectory evaluation: a top view of the ground truth and of the Sim(3)-aligned
// estimate coloured by its error, above the error over time.
#pragma once

#include <string>

#include "kazeslam/eval/ate.hpp"

namespace kazeslam::cli {

// Writes a PNG; throws std::runtime_error naming the file when it cannot be written.
void plot_trajectory_errors(const std::string& path, const eval::Trajectory& ground_truth,
                            const eval::Trajectory& estimate, const eval::Evaluation& evaluation);

}  // namespace kazeslam::cli
