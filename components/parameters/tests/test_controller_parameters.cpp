// The controller's one declaration (controllerParameterSpecs()) becomes the parameter table unchanged, and
// applying to a ControllerConfig is all or nothing.
#include <gtest/gtest.h>

#include <set>

#include "cdik/parameters/controller_parameters.hpp"

namespace cdik::parameters {
namespace {

TEST(ControllerParameters, OneDeclarationPerSpecInOrder) {
  const auto& specs = core::controllerParameterSpecs();
  const std::vector<ParameterDeclaration> declarations = controllerParameterDeclarations();
  ASSERT_EQ(declarations.size(), specs.size());
  const core::ControllerConfig defaults;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    SCOPED_TRACE(specs[i].name);
    EXPECT_EQ(declarations[i].name, specs[i].name);
    EXPECT_EQ(declarations[i].unit, specs[i].unit);
    EXPECT_EQ(declarations[i].read_only, specs[i].read_only);
    EXPECT_EQ(declarations[i].type, specs[i].is_integer ? ParameterType::kInteger : ParameterType::kDouble);
    ASSERT_TRUE(declarations[i].range);
    EXPECT_EQ(declarations[i].range->min_value, specs[i].min_value);
    EXPECT_EQ(declarations[i].range->min_exclusive, specs[i].min_exclusive);
    const auto* integer = std::get_if<std::int64_t>(&declarations[i].default_value);
    const double value = integer ? static_cast<double>(*integer) : std::get<double>(declarations[i].default_value);
    EXPECT_EQ(value, core::parameterValue(defaults, specs[i]));
  }
  EXPECT_NO_THROW(validateDeclarations(declarations));
}

TEST(ControllerParameters, TheIssueListsTheseTunables) {
  std::set<std::string> names;
  for (const ParameterDeclaration& declaration : controllerParameterDeclarations()) names.insert(declaration.name);
  for (const char* name :
       {"clearance", "self_clearance", "horizon", "position_gain", "orientation_gain", "nullspace_gain",
        "baumgarte_beta", "pgs_max_iterations", "pgs_tolerance", "damping", "velocity_scaling", "acceleration_scaling",
        "hold_timeout", "obstacle_timeout", "loop_rate"}) {
    EXPECT_EQ(names.count(name), 1u) << name;
  }
}

TEST(ControllerParameters, ApplyIsAllOrNothing) {
  core::ControllerConfig config;
  EXPECT_TRUE(
      applyToControllerConfig(config, {{"clearance", 0.02}, {"pgs_max_iterations", std::int64_t{50}}}).successful);
  EXPECT_EQ(config.clearance, 0.02);
  EXPECT_EQ(config.pgs_max_iterations, 50);

  const SetOutcome refused = applyToControllerConfig(config, {{"clearance", 0.03}, {"horizon", 9.0}});
  EXPECT_FALSE(refused.successful);
  EXPECT_NE(refused.reason.find("horizon"), std::string::npos) << refused.reason;
  EXPECT_EQ(config.clearance, 0.02);

  EXPECT_FALSE(applyToControllerConfig(config, {{"robots", std::string("x")}}).successful);
}

TEST(ControllerParameters, UnstableCombinationsAreRefusedWithTheRuleAndNothingChanges) {
  // What `ros2 param set /cdik horizon 0.006` reaches (the node applies requests through this function).
  core::ControllerConfig config;
  const SetOutcome overshoot = applyToControllerConfig(config, {{"horizon", 0.006}});
  EXPECT_FALSE(overshoot.successful);
  EXPECT_NE(overshoot.reason.find("overshoots for T < beta dt"), std::string::npos) << overshoot.reason;
  EXPECT_DOUBLE_EQ(config.horizon, core::ControllerConfig{}.horizon);
  const SetOutcome unseen = applyToControllerConfig(config, {{"max_tool_speed", 2.0}});
  EXPECT_FALSE(unseen.successful);
  EXPECT_NE(unseen.reason.find(
                "detection_margin >= max_tool_speed / loop_rate + 1e-9 m (the distance kernel's tolerance) = 0.016 m"),
            std::string::npos)
      << unseen.reason;
  // Together with a wider margin the same speed is fine (an atomic set of both).
  EXPECT_TRUE(applyToControllerConfig(config, {{"max_tool_speed", 2.0}, {"detection_margin", 0.02}}).successful);
  EXPECT_DOUBLE_EQ(config.max_tool_speed, 2.0);
}

TEST(ControllerParameters, ValuesOfAConfigUseTheDeclaredTypes) {
  core::ControllerConfig config;
  config.clearance = 0.04;
  const auto values = controllerParameterValues(config);
  EXPECT_EQ(std::get<double>(values.at("clearance")), 0.04);
  EXPECT_EQ(std::get<std::int64_t>(values.at("pgs_max_iterations")), config.pgs_max_iterations);
}

}  // namespace
}  // namespace cdik::parameters
