// The scene-level reference against the controller's own figure, on both embedded scenes at random postures:
// two computations that share no distance code agree to 1e-6 m on every chain's obstacle and self distance.
#include <gtest/gtest.h>

#include <random>

#include "cdik/core/motion_core.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/reference/independent_distance.hpp"

namespace cdik::reference {
namespace {

void expectAgreement(const std::string& scene_name, unsigned seed) {
  const core::SceneFile scene = core::loadSceneFile(scene_name);
  const core::SceneModel model = core::buildScene(scene.spec);
  IndependentDistance independent(model);
  core::Workspace workspace(model);
  std::mt19937 random(seed);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    core::SceneVector q(model.total_dof);
    for (const core::ChainModel& chain : model.chains) {
      for (int j = 0; j < chain.dof(); ++j) {
        q[chain.dof_offset + j] = chain.default_posture[j] + std::uniform_real_distribution<double>(-0.8, 0.8)(random);
      }
    }
    const SceneDistance reference = independent.at(q);
    if (reference.overlapping_pairs > 0) continue;          // the kernel reports depths there, the reference 0
    core::sceneMinimumDistance(model, workspace, q, 10.0);  // range 10 m: every pair measured exactly
    EXPECT_EQ(reference.uncovered_pairs, 0);
    ++compared;
    for (std::size_t c = 0; c < model.chains.size(); ++c) {
      double own = std::numeric_limits<double>::infinity();
      double own_self = std::numeric_limits<double>::infinity();
      for (int k = 0; k < workspace.contact_count; ++k) {
        const core::Contact& contact = workspace.contacts[static_cast<std::size_t>(k)];
        if (contact.feature != 0) continue;
        const bool in_chain =
            model.robot_bodies[static_cast<std::size_t>(contact.body_a)].chain == static_cast<int>(c) ||
            (contact.body_b >= 0 &&
             model.robot_bodies[static_cast<std::size_t>(contact.body_b)].chain == static_cast<int>(c));
        if (!in_chain) continue;
        if (contact.body_b < 0) {
          own = std::min(own, contact.distance);
        } else {
          own_self = std::min(own_self, contact.distance);
        }
      }
      EXPECT_NEAR(reference.min_distance[c], own, 1e-6) << scene_name << " trial " << trial << " chain " << c;
      if (std::isfinite(own_self) || std::isfinite(reference.min_self_distance[c])) {
        EXPECT_NEAR(reference.min_self_distance[c], own_self, 1e-6) << scene_name << " trial " << trial;
      }
    }
  }
  EXPECT_GT(compared, 20) << scene_name;
}

TEST(SceneReference, AgreesWithTheControllerOnUr10eBox) {
  expectAgreement("ur10e_box", 1);
}

TEST(SceneReference, AgreesWithTheControllerOnBimanualUr5) {
  expectAgreement("bimanual_ur5", 2);
}

}  // namespace
}  // namespace cdik::reference
