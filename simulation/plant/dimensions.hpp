// The largest plant the library simulates, and the vectors sized for it.
//
// A plant's sizes are known only when its spec is read, so its vectors are dynamic, but each has
// a fixed maximum: Eigen keeps the storage inline, and nothing in a simulation step touches the
// heap. A plant that needs more is refused when it is described.
#pragma once

#include <Eigen/Core>

namespace flcgen::sim {

inline constexpr int kMaxStates = 12;
inline constexpr int kMaxInputs = 4;
inline constexpr int kMaxOutputs = 8;

using StateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStates, 1>;
using InputVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxInputs, 1>;
using OutputVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxOutputs, 1>;

// Discrete-time matrices of a linear plant (x' = Ad x + Bd u, y = C x + D u).
using StateMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStates, kMaxStates>;
using InputMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStates, kMaxInputs>;
using OutputMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxOutputs, kMaxStates>;
using FeedthroughMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxOutputs, kMaxInputs>;

}  // namespace flcgen::sim
