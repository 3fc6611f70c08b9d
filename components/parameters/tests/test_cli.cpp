// cdik-param, a separate process, against the test server, another process, each test on its own domain.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "cdik/core/scene_file.hpp"
#include "cdik/parameters/controller_parameters.hpp"
#include "support/dds_test_support.hpp"
#include "support/test_domains.hpp"

namespace cdik::parameters::testing {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// "name: value" as cdik-param get prints a default value (defaults come from the declaration, not this test).
std::string defaultLine(const std::string& name) {
  return name + ": " + formatValue(controllerParameterValues(core::ControllerConfig{}).at(name)) + "\n";
}

CommandResult cdikParam(int domain, std::vector<std::string> arguments) {
  std::vector<std::string> argv = {CDIK_PARAM_EXE, "--domain", std::to_string(domain), "--timeout", "15"};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  return runCommand(argv, std::chrono::seconds(60));
}

TEST(CdikParamCli, ListPrintsEveryDeclaredParameter) {
  TestServer server(kDomainCliList);
  const CommandResult result = cdikParam(kDomainCliList, {"list"});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::string expected;
  for (const ParameterDeclaration& declaration : controllerParameterDeclarations()) expected += declaration.name + "\n";
  expected += "robots\ntopics\n";
  EXPECT_EQ(result.output, expected);
}

TEST(CdikParamCli, SetThenGetThenDescribe) {
  TestServer server(kDomainCliGetSetDescribe);
  const CommandResult set = cdikParam(kDomainCliGetSetDescribe, {"set", "clearance", "0.015", "horizon", "1"});
  ASSERT_EQ(set.exit_code, 0) << set.output;
  EXPECT_EQ(set.output, "set clearance = 0.015\nset horizon = 1.0\n");  // "1" read as the declared double
  EXPECT_TRUE(server.waitForLine("changed clearance = 0.015 (set_parameters)"));

  const CommandResult get =
      cdikParam(kDomainCliGetSetDescribe, {"get", "clearance", "horizon", "pgs_max_iterations", "robots"});
  ASSERT_EQ(get.exit_code, 0) << get.output;
  EXPECT_EQ(get.output,
            "clearance: 0.015\nhorizon: 1.0\n" + defaultLine("pgs_max_iterations") + "robots: [\"ur10e\"]\n");

  const CommandResult describe = cdikParam(kDomainCliGetSetDescribe, {"describe", "clearance", "loop_rate"});
  ASSERT_EQ(describe.exit_code, 0) << describe.output;
  EXPECT_TRUE(contains(describe.output, "clearance:\n  type: double\n")) << describe.output;
  EXPECT_TRUE(contains(describe.output, "constraints: \"unit: m; range: [0, 0.5]\"")) << describe.output;
  EXPECT_TRUE(contains(describe.output, "floating_point_range: [0.0, 0.5]")) << describe.output;
  EXPECT_TRUE(contains(describe.output, "loop_rate:\n  type: double\n")) << describe.output;
  EXPECT_TRUE(contains(describe.output, "read_only: true")) << describe.output;
}

TEST(CdikParamCli, DescribeWithoutNamesDescribesAll) {
  TestServer server(kDomainCliDescribeAll);
  const CommandResult describe = cdikParam(kDomainCliDescribeAll, {"describe"});
  ASSERT_EQ(describe.exit_code, 0) << describe.output;
  for (const ParameterDeclaration& declaration : controllerParameterDeclarations()) {
    EXPECT_TRUE(contains(describe.output, "\n" + declaration.name + ":\n") ||
                describe.output.rfind(declaration.name + ":\n", 0) == 0)
        << declaration.name;
  }
  EXPECT_TRUE(contains(describe.output, "robots:\n  type: string array\n")) << describe.output;
}

TEST(CdikParamCli, EveryRejectionIsReportedAndKeepsTheOldValue) {
  TestServer server(kDomainCliRejections);
  struct Case {
    std::vector<std::string> arguments;
    std::string reason;
  };
  const std::vector<Case> cases = {
      {{"set", "clearance", "0.9"}, "out of the allowed range [0, 0.5]"},
      {{"set", "clearance", "nan"}, "not a number"},
      {{"set", "clearance", "wide"}, "has type double, got a value of type string"},
      {{"set", "pgs_max_iterations", "2.5"}, "has type integer, got a value of type double"},
      {{"set", "loop_rate", "250"}, "read-only"},
      {{"set", "no_such_parameter", "1"}, "not declared"},
  };
  for (const Case& c : cases) {
    const CommandResult result = cdikParam(kDomainCliRejections, c.arguments);
    EXPECT_EQ(result.exit_code, 1) << result.output;
    EXPECT_TRUE(contains(result.output, "rejected " + c.arguments[1] + ": ")) << result.output;
    EXPECT_TRUE(contains(result.output, c.reason)) << result.output;
  }
  const CommandResult get = cdikParam(kDomainCliRejections, {"get", "clearance", "pgs_max_iterations", "loop_rate"});
  EXPECT_EQ(get.output, defaultLine("clearance") + defaultLine("pgs_max_iterations") + defaultLine("loop_rate"));
  const CommandResult unknown = cdikParam(kDomainCliRejections, {"get", "no_such_parameter"});
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_TRUE(contains(unknown.output, "not declared")) << unknown.output;
}

TEST(CdikParamCli, SetAtomicChangesAllOrNothing) {
  TestServer server(kDomainCliSetAtomic);
  const CommandResult refused = cdikParam(kDomainCliSetAtomic, {"set-atomic", "clearance", "0.03", "horizon", "5"});
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_TRUE(contains(refused.output, "rejected (nothing changed): parameter 'horizon'")) << refused.output;
  EXPECT_EQ(cdikParam(kDomainCliSetAtomic, {"get", "clearance", "horizon"}).output,
            defaultLine("clearance") + defaultLine("horizon"));

  const CommandResult accepted = cdikParam(kDomainCliSetAtomic, {"set-atomic", "clearance", "0.03", "horizon", "0.5"});
  EXPECT_EQ(accepted.exit_code, 0) << accepted.output;
  EXPECT_EQ(cdikParam(kDomainCliSetAtomic, {"get", "clearance", "horizon"}).output, "clearance: 0.03\nhorizon: 0.5\n");
}

TEST(CdikParamCli, DumpLoadsAsASceneFilesParameters) {
  TestServer server(kDomainCliDump);
  ASSERT_EQ(cdikParam(kDomainCliDump, {"set", "clearance", "0.02", "pgs_max_iterations", "42"}).exit_code, 0);
  const CommandResult dump = cdikParam(kDomainCliDump, {"dump"});
  ASSERT_EQ(dump.exit_code, 0) << dump.output;
  EXPECT_TRUE(contains(dump.output, "#   robots: [\"ur10e\"]")) << dump.output;

  // Put the dump into a real scene in place of its own parameters, and load it with the scene loader.
  YAML::Node scene = YAML::Load(core::embeddedSceneYaml("ur10e_box"));
  scene["parameters"] = YAML::Load(dump.output)["parameters"];
  YAML::Emitter emitter;
  emitter << scene;
  const core::SceneFile loaded = core::parseSceneYaml(emitter.c_str(), "dump", "");
  EXPECT_EQ(loaded.config.clearance, 0.02);
  EXPECT_EQ(loaded.config.pgs_max_iterations, 42);
  core::ControllerConfig expected;
  expected.clearance = 0.02;
  expected.pgs_max_iterations = 42;
  for (const core::ParameterSpec& spec : core::controllerParameterSpecs()) {
    EXPECT_EQ(core::parameterValue(loaded.config, spec), core::parameterValue(expected, spec)) << spec.name;
  }
}

TEST(CdikParamCli, SaysSoWhenNoServerAnswers) {
  const CommandResult result =
      runCommand({CDIK_PARAM_EXE, "--domain", std::to_string(kDomainCliNoServer), "--timeout", "1", "list"},
                 std::chrono::seconds(30));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(contains(result.output, "no parameter server /cdik answered on DDS domain 164 within 1 s"))
      << result.output;
}

}  // namespace
}  // namespace cdik::parameters::testing
