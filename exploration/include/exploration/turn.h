#pragma once

namespace rbpf::exploration {

// The turn in place at a goal stops this close to the goal's heading at the tightest, whatever
// the laser's field of view and margin ask for. The navigation and the information-gain planner's
// simulated turn share it, so the planner predicts the turn the robot makes.
inline constexpr double kMinTurnTolerance_rad = 0.15;

}  // namespace rbpf::exploration
