// The joint-state checks and their merge without DDS (test_dds_endpoints.cpp has them through the intake).
#include <gtest/gtest.h>

#include <limits>

#include "cdik/node/joint_state_validation.hpp"

namespace cdik::node {
namespace {

TEST(JointStateValidation, RefusesSizesThatDifferAndValuesNotFinite) {
  EXPECT_EQ(checkJointState({"a", "b"}, {1.0}, {}), "sizes differ: 2 names, 1 positions, 0 velocities");
  EXPECT_EQ(checkJointState({"a"}, {1.0}, {1.0, 2.0}), "sizes differ: 1 names, 1 positions, 2 velocities");
  EXPECT_EQ(checkJointState({"a"}, {std::numeric_limits<double>::quiet_NaN()}, {}),
            "a position or velocity is not finite");
  EXPECT_EQ(checkJointState({"a"}, {1.0}, {std::numeric_limits<double>::infinity()}),
            "a position or velocity is not finite");
  EXPECT_EQ(checkJointState({"a"}, {1.0}, {}), "");
  EXPECT_EQ(checkJointState({}, {}, {}), "");
}

TEST(JointStateValidation, MergesKnownNamesUntilComplete) {
  JointStateAssembler assembler({"j1", "j2"});
  EXPECT_FALSE(assembler.state().complete);
  assembler.merge({"gripper", "j2"}, {9.0, 0.5}, {1.0, 2.0}, 100);
  EXPECT_FALSE(assembler.state().complete);
  EXPECT_EQ(assembler.state().q[1], 0.5);
  EXPECT_EQ(assembler.state().oldest_update_ns, 0);
  // A name given twice takes its last value; no velocities: the earlier ones stay, has_velocity needs all.
  assembler.merge({"j1", "j1"}, {0.1, 0.2}, {}, 200);
  EXPECT_TRUE(assembler.state().complete);
  EXPECT_FALSE(assembler.state().has_velocity);
  EXPECT_EQ(assembler.state().q[0], 0.2);
  EXPECT_EQ(assembler.state().qd[1], 2.0);
  EXPECT_EQ(assembler.state().oldest_update_ns, 100);
}

}  // namespace
}  // namespace cdik::node
