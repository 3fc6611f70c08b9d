#pragma once
// A ControlLoop on the embedded ur10e_box scene without DDS: a recording CommandSink, the loop's own slots
// fed by the test, and a synthetic monotonic clock (runCycle takes `now`), so that hold timing is exact.

#include <memory>
#include <string>
#include <vector>

#include "cdik/core/ik_search.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/node/clock.hpp"
#include "cdik/node/control_loop.hpp"
#include "cdik/tools/circumnavigation.hpp"

namespace cdik::node::testing {

class RecordingSink final : public CommandSink {
 public:
  explicit RecordingSink(int dof) {
    last_q = core::SceneVector::Zero(dof);
    last_qd = core::SceneVector::Zero(dof);
  }
  bool publishCommand(const core::SceneVector& q, const core::SceneVector& qd, std::int64_t stamp) noexcept override {
    last_q = q;
    last_qd = qd;
    last_stamp = stamp;
    ++count;
    return true;
  }
  core::SceneVector last_q;
  core::SceneVector last_qd;
  std::int64_t last_stamp = 0;
  int count = 0;
};

struct Ur10eBox {
  core::SceneFile scene = core::loadSceneFile("ur10e_box");
  core::SceneModel model = core::buildScene(scene.spec);
  std::vector<tools::PoseSample> path = tools::makeCircumnavigation({});
  core::SceneVector q_start;

  Ur10eBox() {
    std::array<core::ChainTarget, core::kMaxChains> targets{};
    targets[0] = {path.front().X_ST, true};
    std::string why;
    q_start = core::findCollisionFreeIk(model, scene.config, targets, {}, why).value().q;
  }
};

inline const Ur10eBox& ur10eBox() {
  static const Ur10eBox instance;
  return instance;
}

struct LoopFixture {
  explicit LoopFixture(ControlLoop::Settings settings = {}, ObstacleProvider* provider = nullptr,
                       const core::ControllerConfig* config = nullptr)
      : mailbox(config != nullptr ? *config : ur10eBox().scene.config),
        sink(ur10eBox().model.total_dof),
        loop(ur10eBox().model, settings, mailbox, inputs, provider != nullptr ? *provider : unbuilt, sink,
             ur10eBox().q_start) {}

  /// An accepted pose of the arm arriving at monotonic time `at_ns`, stamped `stamp_ns` by its publisher
  /// (< 0: stamped at its arrival).
  void poseArrives(const Eigen::Isometry3d& X_ST, std::int64_t at_ns, std::int64_t stamp_ns = -1) {
    const std::uint64_t sequence = ++poses_accepted;  // as the intake counts them: one count for every slot buffer
    inputs.targets[0].publishWith([&](TargetSample& target) {
      target.X_ST = X_ST;
      target.received_ns = at_ns;
      target.stamp_ns = stamp_ns < 0 ? at_ns : stamp_ns;
      target.sequence = sequence;
    });
  }

  const LoopSnapshot& snapshot() {
    loop.snapshots().update();
    return loop.snapshots().front();
  }

  std::uint64_t poses_accepted = 0;
  ConfigMailbox mailbox;
  LoopInputs inputs;
  UnbuiltObstaclePipeline unbuilt;
  RecordingSink sink;
  ControlLoop loop;
};

}  // namespace cdik::node::testing
