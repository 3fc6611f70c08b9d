#pragma once
// The operator's path on the bimanual scene (bimanual_ur5: two UR5 with gripper boxes over a table with a central
// box) that the report runs every method on, the paper's Section III-B in miniature: both hands reach for the
// same point just above the central box and come back (contacts with the box, the table and between the arms;
// the cdik_bench_cycle reach), then hand over face to face above it: the grippers pushed 4 cm into each other and
// wiggled (+-3 cm, +-0.1 rad, the BM_StepBimanualHandOver case), then apart. Frames: S the scene frame, T each
// chain's tool frame; units m, s, rad.

#include <vector>

#include "cdik/core/scene_model.hpp"
#include "cdik/tools/trajectory_csv.hpp"

namespace cdik::tools {

struct BimanualPathOptions {
  double sample_rate = 125.0;                      ///< Hz, the operator's sampling
  Eigen::Vector3d p_S_reach{0.55, 0.0, -0.10};     ///< m: where both tools reach to (above the central box)
  double reach_period = 10.0;                      ///< s: out to it and back, 0.5 - 0.5 cos(2 pi t / period)
  Eigen::Vector3d p_S_hand_over{0.45, 0.0, 0.10};  ///< m: the middle between the tools at the hand-over
  double hand_over_gap = 0.30;                     ///< m: the grippers' gap where the hand-over starts
  double push = 0.04;                              ///< m: how far the grippers are pushed into each other
  double closing_speed = 0.12;                     ///< m/s
  double wiggle = 4.0;                             ///< s of wiggling, +-wiggle_offset and +-wiggle_angle at 0.5 Hz
  double wiggle_offset = 0.03;                     ///< m, along x
  double wiggle_angle = 0.1;                       ///< rad, about x
  double gripper_half_width = 0.03;                ///< m: tool origin to the gripper box's face, along y
};

/// Samples from t = 0 for the model's first two chains (the first at +y, as bimanual_ur5's left), starting from
/// the tool poses of their default postures. Throws std::invalid_argument for a model without two chains.
std::vector<PoseSample> makeBimanualPath(const core::SceneModel& model, const BimanualPathOptions& options = {});

}  // namespace cdik::tools
