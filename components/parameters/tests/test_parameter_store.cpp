// ParameterStore decides what a set does; these cover every rejection path and the all-or-nothing rule
// without DDS (the multi-process tests check the same paths end to end).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cdik/parameters/parameter_store.hpp"

namespace cdik::parameters {
namespace {

std::vector<ParameterDeclaration> sampleTable() {
  ParameterDeclaration clearance;
  clearance.name = "clearance";
  clearance.type = ParameterType::kDouble;
  clearance.default_value = 0.01;
  clearance.unit = "m";
  clearance.range = NumericRange{0.0, 0.5, false, false};
  clearance.description = "obstacle clearance";

  ParameterDeclaration horizon = clearance;
  horizon.name = "horizon";
  horizon.default_value = 0.2;
  horizon.unit = "s";
  horizon.range = NumericRange{0.0, 2.0, true, false};

  ParameterDeclaration iterations;
  iterations.name = "pgs_max_iterations";
  iterations.type = ParameterType::kInteger;
  iterations.default_value = std::int64_t{100};
  iterations.range = NumericRange{1, 10000, false, false};

  ParameterDeclaration verbose;
  verbose.name = "solver.verbose";
  verbose.type = ParameterType::kBool;
  verbose.default_value = false;

  return {clearance,
          horizon,
          iterations,
          verbose,
          readOnlyParameter("loop_rate", 125.0, "control rate", "Hz"),
          readOnlyParameter("robots", std::vector<std::string>{"ur10e"}, "robots")};
}

SetOutcome acceptAll(const std::vector<NamedValue>&) {
  return SetOutcome::accepted();
}

class ParameterStoreTest : public ::testing::Test {
 protected:
  ParameterStore store{sampleTable()};

  void expectRejected(const NamedValue& update, const std::string& reason_part) {
    SCOPED_TRACE(update.name + " = " + formatValue(update.value));
    const ParameterValue* before = store.value(update.name);
    const ParameterValue old_value = before ? *before : ParameterValue{};
    const BatchResult result = store.set({update}, acceptAll);
    EXPECT_FALSE(result.successful);
    EXPECT_NE(result.reason.find(reason_part), std::string::npos) << result.reason;
    ASSERT_EQ(result.rejections.size(), 1u);
    EXPECT_EQ(result.rejections[0].name, update.name);
    if (before) {
      EXPECT_EQ(*store.value(update.name), old_value);
    }
  }
};

TEST_F(ParameterStoreTest, AcceptsAValueOfTheDeclaredTypeInRange) {
  const BatchResult result = store.set({{"clearance", 0.015}}, acceptAll);
  EXPECT_TRUE(result.successful) << result.reason;
  EXPECT_EQ(std::get<double>(*store.value("clearance")), 0.015);
}

TEST_F(ParameterStoreTest, RejectsWrongTypesAsRos2Does) {
  expectRejected({"clearance", std::int64_t{1}}, "send 1.0, not 1");
  expectRejected({"clearance", std::string("0.1")}, "has type double, got a value of type string");
  expectRejected({"pgs_max_iterations", 5.0}, "has type integer, got a value of type double");
  expectRejected({"solver.verbose", std::int64_t{1}}, "has type bool");
  expectRejected({"clearance", ParameterValue{}}, "cannot be undeclared");
}

TEST_F(ParameterStoreTest, RejectsOutOfRangeWithTheRangeInTheReason) {
  expectRejected({"clearance", 0.6}, "out of the allowed range [0, 0.5]");
  expectRejected({"clearance", -0.001}, "out of the allowed range");
  expectRejected({"horizon", 0.0}, "(0, 2]");  // exclusive lower bound
  expectRejected({"pgs_max_iterations", std::int64_t{0}}, "[1, 10000]");
  expectRejected({"clearance", std::numeric_limits<double>::infinity()}, "out of the allowed range");
}

TEST_F(ParameterStoreTest, RejectsNaN) {
  expectRejected({"clearance", std::nan("")}, "not a number");
}

TEST_F(ParameterStoreTest, RejectsReadOnlyAndUnknown) {
  expectRejected({"loop_rate", 100.0}, "read-only");
  expectRejected({"robots", std::vector<std::string>{"ur5"}}, "read-only");
  expectRejected({"no_such_parameter", 1.0}, "not declared");
}

TEST_F(ParameterStoreTest, BatchesAreAllOrNothing) {
  const BatchResult mixed = store.set({{"clearance", 0.02}, {"horizon", 5.0}}, acceptAll);
  EXPECT_FALSE(mixed.successful);
  ASSERT_EQ(mixed.rejections.size(), 1u);
  EXPECT_EQ(mixed.rejections[0].name, "horizon");
  EXPECT_EQ(std::get<double>(*store.value("clearance")), 0.01);

  const BatchResult twice = store.set({{"clearance", 0.02}, {"clearance", 0.03}}, acceptAll);
  EXPECT_FALSE(twice.successful);
  EXPECT_NE(twice.reason.find("more than once"), std::string::npos);

  const BatchResult both = store.set({{"clearance", 0.02}, {"horizon", 0.5}}, acceptAll);
  EXPECT_TRUE(both.successful) << both.reason;
  EXPECT_EQ(std::get<double>(*store.value("clearance")), 0.02);
  EXPECT_EQ(std::get<double>(*store.value("horizon")), 0.5);
}

TEST_F(ParameterStoreTest, TheOwnersRefusalKeepsEveryOldValue) {
  int calls = 0;
  const BatchResult result = store.set({{"clearance", 0.02}, {"horizon", 0.5}}, [&](const std::vector<NamedValue>& b) {
    ++calls;
    EXPECT_EQ(b.size(), 2u);
    return SetOutcome::rejected("clearance and horizon disagree");
  });
  EXPECT_EQ(calls, 1);
  EXPECT_FALSE(result.successful);
  EXPECT_EQ(result.reason, "clearance and horizon disagree");
  EXPECT_EQ(result.rejections.size(), 2u);
  EXPECT_EQ(std::get<double>(*store.value("clearance")), 0.01);
  EXPECT_EQ(std::get<double>(*store.value("horizon")), 0.2);
}

TEST_F(ParameterStoreTest, TheOwnerIsNotAskedWhenTheTableRejects) {
  bool called = false;
  store.set({{"clearance", 9.0}}, [&](const std::vector<NamedValue>&) {
    called = true;
    return SetOutcome::accepted();
  });
  EXPECT_FALSE(called);
}

TEST_F(ParameterStoreTest, ListFollowsRclcppPrefixAndDepthRules) {
  const ListResult all = store.list({}, 0);
  EXPECT_EQ(all.names.size(), 6u);
  EXPECT_EQ(all.prefixes, std::vector<std::string>{"solver"});
  const ListResult top = store.list({}, 1);
  EXPECT_EQ(std::count(top.names.begin(), top.names.end(), "solver.verbose"), 0);
  const ListResult solver = store.list({"solver"}, 0);
  EXPECT_EQ(solver.names, std::vector<std::string>{"solver.verbose"});
}

TEST(ParameterStoreConstruction, InitialValuesOverrideDefaultsAndAreChecked) {
  ParameterStore store(sampleTable(), {{"clearance", 0.03}, {"loop_rate", 250.0}});
  EXPECT_EQ(std::get<double>(*store.value("clearance")), 0.03);
  EXPECT_EQ(std::get<double>(*store.value("loop_rate")), 250.0);
  EXPECT_THROW(ParameterStore(sampleTable(), {{"clearance", 3.0}}), std::invalid_argument);
  EXPECT_THROW(ParameterStore(sampleTable(), {{"nope", 3.0}}), std::invalid_argument);
}

TEST(ParameterStoreConstruction, RejectsABadTable) {
  std::vector<ParameterDeclaration> table = sampleTable();
  table.push_back(table.front());
  EXPECT_THROW(ParameterStore{table}, std::invalid_argument);  // duplicate
  table = sampleTable();
  table[0].default_value = std::int64_t{0};
  EXPECT_THROW(ParameterStore{table}, std::invalid_argument);  // default of another type
  table = sampleTable();
  table[0].default_value = 0.9;
  EXPECT_THROW(ParameterStore{table}, std::invalid_argument);  // default out of range
}

}  // namespace
}  // namespace cdik::parameters
