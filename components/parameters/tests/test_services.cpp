// The six services on the wire, through ParameterClient (which writes exactly what an rmw_fastrtps client
// writes) in this process against the test server in another: every rejection path with raw typed values,
// the rejection hook, the all-or-nothing atomic set, and correlation with several client processes at once.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "cdik/parameters/controller_parameters.hpp"
#include "cdik/parameters/parameter_client.hpp"
#include "cdik/parameters/wire_conversion.hpp"
#include "support/dds_test_support.hpp"
#include "support/test_domains.hpp"

namespace cdik::parameters::testing {
namespace {

using rcl_interfaces::msg::dds_::Parameter_;

Parameter_ parameter(const std::string& name, const ParameterValue& value) {
  return toWire(NamedValue{name, value});
}

// A default from the declaration (ControllerConfig's), so the tests follow the controller's defaults.
ParameterValue defaultOf(const std::string& name) {
  return controllerParameterValues(core::ControllerConfig{}).at(name);
}

class ServiceTest : public ::testing::Test {
 protected:
  void connect(int domain, std::vector<std::string> server_arguments = {}) {
    server_ = std::make_unique<TestServer>(domain, server_arguments);
    participant_ = std::make_unique<TestParticipant>(domain);
    client_ = std::make_unique<ParameterClient>(participant_->get(), "/cdik");
    ASSERT_TRUE(client_->waitForServices(kMatchTimeout)) << "the six services did not match";
  }

  ParameterValue get(const std::string& name) {
    const auto values = client_->getParameters({name}, kReplyTimeout);
    EXPECT_TRUE(values && values->size() == 1);
    if (!values || values->empty()) return {};
    return fromWire(values->front()).value_or(ParameterValue{});
  }

  rcl_interfaces::msg::dds_::SetParametersResult_ setOne(const Parameter_& wire) {
    const auto results = client_->setParameters({wire}, kReplyTimeout);
    EXPECT_TRUE(results && results->size() == 1);
    return results && !results->empty() ? results->front() : rcl_interfaces::msg::dds_::SetParametersResult_{};
  }

  std::unique_ptr<TestServer> server_;
  std::unique_ptr<TestParticipant> participant_;
  std::unique_ptr<ParameterClient> client_;
};

TEST_F(ServiceTest, EveryRejectionPathGivesAReasonAndKeepsTheOldValue) {
  connect(kDomainRejections);
  rcl_interfaces::msg::dds_::ParameterValue_ bad_type_code;
  bad_type_code.type(42);
  Parameter_ bad_type;
  bad_type.name("clearance");
  bad_type.value(bad_type_code);
  struct Case {
    std::string what;
    Parameter_ wire;
    std::string reason;
  };
  const std::vector<Case> cases = {
      {"integer for a double", parameter("clearance", std::int64_t{1}),
       "ROS 2 parameters are strictly typed: send 1.0"},
      {"string for a double", parameter("clearance", std::string("0.1")), "got a value of type string"},
      {"double for an integer", parameter("pgs_max_iterations", 50.0), "has type integer, got a value of type double"},
      {"bool for a double", parameter("damping", true), "got a value of type bool"},
      {"not set (undeclare)", parameter("clearance", ParameterValue{}), "cannot be undeclared"},
      {"no ROS type", bad_type, "type code 42"},
      {"above the range", parameter("clearance", 0.9), "out of the allowed range [0, 0.5]"},
      {"exclusive bound", parameter("horizon", 0.0), "out of the allowed range (0, 2]"},
      {"integer range", parameter("pgs_max_iterations", std::int64_t{0}), "out of the allowed range [1, 10000]"},
      {"NaN", parameter("clearance", std::nan("")), "not a number"},
      {"read-only double", parameter("loop_rate", 250.0), "read-only"},
      {"read-only array", parameter("robots", std::vector<std::string>{"ur5"}), "read-only"},
      {"unknown name", parameter("no_such_parameter", 1.0), "not declared"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const auto result = setOne(c.wire);
    EXPECT_FALSE(result.successful());
    EXPECT_NE(result.reason().find(c.reason), std::string::npos) << result.reason();
    // The hook the node reports rejections through fires for each, with the same reason.
    const auto hook = server_->waitForLine("rejected " + c.wire.name() + " (set_parameters): ");
    ASSERT_TRUE(hook);
    EXPECT_NE(hook->find(c.reason), std::string::npos) << *hook;
  }
  EXPECT_EQ(get("clearance"), defaultOf("clearance"));
  EXPECT_EQ(get("horizon"), defaultOf("horizon"));
  EXPECT_EQ(get("pgs_max_iterations"), defaultOf("pgs_max_iterations"));
  EXPECT_EQ(get("loop_rate"), defaultOf("loop_rate"));
  EXPECT_EQ(get("robots"), ParameterValue{std::vector<std::string>{"ur10e"}});
  EXPECT_EQ(get("no_such_parameter"), ParameterValue{});
}

TEST_F(ServiceTest, SetParametersTreatsEachParameterOnItsOwn) {
  connect(kDomainRejectionHook);
  const auto results = client_->setParameters(
      {parameter("clearance", 0.02), parameter("horizon", 7.0), parameter("damping", 0.05)}, kReplyTimeout);
  ASSERT_TRUE(results);
  ASSERT_EQ(results->size(), 3u);
  EXPECT_TRUE((*results)[0].successful());
  EXPECT_FALSE((*results)[1].successful());
  EXPECT_TRUE((*results)[2].successful());
  EXPECT_EQ(get("clearance"), ParameterValue{0.02});
  EXPECT_EQ(get("horizon"), defaultOf("horizon"));
  EXPECT_EQ(get("damping"), ParameterValue{0.05});
  EXPECT_TRUE(server_->waitForLine("rejected horizon (set_parameters): "));
}

TEST_F(ServiceTest, SetAtomicallyIsAllOrNothing) {
  connect(kDomainAtomic);
  const auto refused = client_->setParametersAtomically(
      {parameter("clearance", 0.03), parameter("self_clearance", 0.004), parameter("horizon", 5.0)}, kReplyTimeout);
  ASSERT_TRUE(refused);
  EXPECT_FALSE(refused->successful());
  EXPECT_NE(refused->reason().find("parameter 'horizon'"), std::string::npos) << refused->reason();
  EXPECT_EQ(get("clearance"), defaultOf("clearance"));
  EXPECT_EQ(get("self_clearance"), defaultOf("self_clearance"));

  const auto twice =
      client_->setParametersAtomically({parameter("clearance", 0.03), parameter("clearance", 0.04)}, kReplyTimeout);
  ASSERT_TRUE(twice);
  EXPECT_FALSE(twice->successful());
  EXPECT_EQ(get("clearance"), defaultOf("clearance"));

  const auto accepted = client_->setParametersAtomically(
      {parameter("clearance", 0.03), parameter("self_clearance", 0.004), parameter("horizon", 0.5)}, kReplyTimeout);
  ASSERT_TRUE(accepted);
  EXPECT_TRUE(accepted->successful()) << accepted->reason();
  EXPECT_EQ(get("clearance"), ParameterValue{0.03});
  EXPECT_EQ(get("self_clearance"), ParameterValue{0.004});
  EXPECT_EQ(get("horizon"), ParameterValue{0.5});
}

TEST_F(ServiceTest, AnAtomicSetTheNodeRefusesChangesNothing) {
  // The table accepts both values; the node's apply callback refuses the batch because of one of them.
  connect(kDomainAtomicRefusedByNode, {"--refuse", "damping"});
  const auto refused =
      client_->setParametersAtomically({parameter("clearance", 0.03), parameter("damping", 0.05)}, kReplyTimeout);
  ASSERT_TRUE(refused);
  EXPECT_FALSE(refused->successful());
  EXPECT_EQ(refused->reason(), "the test server refuses damping");
  EXPECT_EQ(get("clearance"), defaultOf("clearance"));
  EXPECT_EQ(get("damping"), defaultOf("damping"));
  EXPECT_TRUE(server_->waitForLine("rejected clearance (set_parameters_atomically): the test server refuses damping"));
  EXPECT_TRUE(server_->waitForLine("rejected damping (set_parameters_atomically): the test server refuses damping"));
}

TEST(ServiceCorrelation, SeveralClientsAtOnceEachGetExactlyTheirOwnReplies) {
  TestServer server(kDomainCorrelation);
  struct Client {
    std::string parameter;
    std::string step;
  };
  const std::vector<Client> specs = {
      {"clearance", "0.001"}, {"self_clearance", "0.001"}, {"horizon", "0.01"}, {"damping", "0.01"}};
  const int rounds = 25;
  std::vector<std::unique_ptr<ChildProcess>> clients;
  for (const Client& spec : specs) {
    clients.push_back(std::make_unique<ChildProcess>(std::vector<std::string>{
        CDIK_PARAM_TEST_CLIENT_EXE, "--domain", std::to_string(kDomainCorrelation), "--parameter", spec.parameter,
        "--step", spec.step, "--rounds", std::to_string(rounds)}));
  }
  for (auto& client : clients) {
    ASSERT_TRUE(client->waitForLine([](const std::string& l) { return l == "matched"; }, kMatchTimeout));
  }
  for (auto& client : clients) client->writeStdin("go\n");  // all start together
  std::uint64_t foreign_total = 0;
  const std::regex done(R"(done replies=(\d+) foreign=(\d+))");
  for (std::size_t i = 0; i < clients.size(); ++i) {
    std::vector<std::string> lines;
    const auto last = clients[i]->waitForLine([](const std::string& l) { return l.rfind("done", 0) == 0; },
                                              std::chrono::seconds(120), &lines);
    ASSERT_TRUE(last) << specs[i].parameter;
    std::smatch match;
    ASSERT_TRUE(std::regex_match(*last, match, done)) << *last;
    EXPECT_EQ(std::stoull(match[1]), 2u * rounds) << specs[i].parameter;
    foreign_total += std::stoull(match[2]);
    EXPECT_EQ(clients[i]->wait(std::chrono::seconds(30)), 0) << specs[i].parameter << ": " << lines.front();
  }
  // Every client's reply reader also receives the other clients' replies: the filtering was exercised.
  EXPECT_GT(foreign_total, 0u);
}

}  // namespace
}  // namespace cdik::parameters::testing
