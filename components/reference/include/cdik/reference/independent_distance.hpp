#pragma once
// The independent minimum distance the tools print beside the controller's own: the robot placed at joint
// positions q by the core, every pair measured by cdik_reference (brute force, certified; no code shared with
// the core's distance kernel). Units: m.

#include "cdik/core/motion_core.hpp"
#include "cdik/core/scene_model.hpp"
#include "cdik/reference/scene_distance.hpp"

namespace cdik::reference {

class IndependentDistance {
 public:
  explicit IndependentDistance(const core::SceneModel& model) : model_(model), reference_(model), placed_(model) {}

  /// Every pair of the scene at q (static obstacles and self pairs); `figures`: SceneReference::measure.
  SceneDistance at(const core::SceneVector& q, unsigned figures = SceneDistance::kPerChain) {
    core::sceneMinimumDistance(model_, placed_, q, 0.0);  // places the bodies; its own distances are not used
    return reference_.measure(model_, placed_, figures);
  }

 private:
  const core::SceneModel& model_;
  SceneReference reference_;
  core::Workspace placed_;
};

}  // namespace cdik::reference
