// Tests of the test: the kit's checks, run on the deliberately broken modules built from
// broken/broken_primitive.cpp, must fail exactly where each module breaks its rule, and pass
// on the control module (broken_none) that breaks nothing.
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "primgrasp/testing/conformance.h"

namespace pt = primgrasp::testing;

namespace {

pt::PluginCase broken_case(const std::string& variant) {
  pt::PluginCase c;
  c.kind = primgrasp::PluginKind::kPrimitive;
  c.name = "broken_" + variant;
  pt::Sample s;
  s.shape = "sphere";
  s.center = {0.0, 0.0, 0.04};
  s.radius = 0.04;
  c.samples = {s};
  c.tolerances.grasp_distance = 0.005;  // g_p is the sphere's top, on the visible surface
  // The variant's own strategy module when it breaks a grasp rule, else the control's.
  const bool fit_only = variant == "nondeterministic" || variant == "throws" ||
                        variant == "bad_defaults" || variant == "stale_inliers";
  c.strategies = {fit_only ? std::string("broken_none") : c.name};
  return c;
}

// The variant's grasp strategy, on the samples its primitive fits.
pt::PluginCase broken_strategy_case(const std::string& variant) {
  pt::PluginCase c = broken_case(variant);
  c.kind = primgrasp::PluginKind::kGraspStrategy;
  c.primitive = c.name;
  c.strategies.clear();
  return c;
}

class KitCatches : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    registry_ = std::make_unique<primgrasp::PluginRegistry>();
    registry_->add_search_path(PG_BROKEN_DIR);  // real plugins: the default dir after it
  }
  static void TearDownTestSuite() { registry_.reset(); }

  // The check fails and one of its lines contains `expected`.
  static void expect_caught(const std::string& variant, const std::string& check,
                            const std::string& expected) {
    const pt::CheckResult r = pt::run_check(*registry_, broken_case(variant), check);
    ASSERT_FALSE(r.passed()) << variant << ": check '" << check << "' did not catch it";
    bool found = false;
    for (const std::string& f : r.failures) found = found || f.find(expected) != std::string::npos;
    EXPECT_TRUE(found) << variant << ": expected a failure mentioning '" << expected << "', got\n"
                       << r.message();
  }
  static void expect_passes(const std::string& variant, const std::string& check) {
    const pt::CheckResult r = pt::run_check(*registry_, broken_case(variant), check);
    EXPECT_TRUE(r.passed()) << variant << ": check '" << check << "' should pass:\n" << r.message();
  }
  static std::unique_ptr<primgrasp::PluginRegistry> registry_;
};
std::unique_ptr<primgrasp::PluginRegistry> KitCatches::registry_;

TEST_F(KitCatches, ControlPassesEveryCheck) {
  for (const std::string& check : pt::check_names(primgrasp::PluginKind::kPrimitive)) {
    expect_passes("none", check);
  }
}

TEST_F(KitCatches, ControlStrategyPassesEveryCheck) {
  for (const std::string& check : pt::check_names(primgrasp::PluginKind::kGraspStrategy)) {
    const pt::CheckResult r = pt::run_check(*registry_, broken_strategy_case("none"), check);
    EXPECT_TRUE(r.passed()) << "check '" << check << "' should pass:\n" << r.message();
  }
}

TEST_F(KitCatches, StrategyMakesALabelItDoesNotDeclare) {
  const pt::CheckResult r =
      pt::run_check(*registry_, broken_strategy_case("undeclared_label"), "labels");
  ASSERT_FALSE(r.passed());
  EXPECT_NE(r.message().find("grasp 'top' is not among labels()"), std::string::npos)
      << r.message();
  EXPECT_TRUE(
      pt::run_check(*registry_, broken_strategy_case("undeclared_label"), "samples").passed());
}

TEST_F(KitCatches, StrategyChecksCatchABadGrasp) {
  const pt::CheckResult r = pt::run_check(*registry_, broken_strategy_case("nan_pose"), "samples");
  ASSERT_FALSE(r.passed());
  EXPECT_NE(r.message().find("pose is not finite"), std::string::npos) << r.message();
}

TEST_F(KitCatches, NanPose) {
  expect_caught("nan_pose", "samples", "pose is not finite");
  expect_passes("nan_pose", "degenerate");
}

TEST_F(KitCatches, NonOrthonormalPose) {
  expect_caught("non_orthonormal", "samples", "not orthonormal");
}

TEST_F(KitCatches, LeftHandedPose) {
  expect_caught("left_handed", "samples", "not right-handed");
  // A flipped axis keeps R orthonormal: only the handedness line may fire.
  const pt::CheckResult r = pt::run_check(*registry_, broken_case("left_handed"), "samples");
  for (const std::string& f : r.failures) {
    EXPECT_EQ(f.find("orthonormal"), std::string::npos) << f;
  }
}

TEST_F(KitCatches, GraspsFarFromCluster) {
  expect_caught("far_grasps", "samples", "bounding box");
  expect_passes("far_grasps", "deterministic");
}

TEST_F(KitCatches, FingersNotOmegaApart) {
  expect_caught("omega", "samples", "expected Omega");
}

TEST_F(KitCatches, NoGraspAndNoMissingGroup) {
  expect_caught("silent", "samples", "no missing group says why");
}

TEST_F(KitCatches, GroupBothMadeAndMissing) {
  expect_caught("made_and_missing", "samples", "also made as a grasp");
  expect_passes("made_and_missing", "deterministic");
}

TEST_F(KitCatches, Nondeterministic) {
  expect_caught("nondeterministic", "deterministic", "differ");
}

TEST_F(KitCatches, ThrowsOnDegenerateInput) {
  expect_caught("throws", "degenerate", "threw");
  expect_passes("throws", "samples");
}

TEST_F(KitCatches, StaleDataLeftInAReusedResult) {
  expect_caught("stale_inliers", "samples", "fit_into over a stale result differs");
  expect_caught("stale_inliers", "degenerate", "fit_into over a stale result differs");
  expect_passes("stale_inliers", "deterministic");
}

TEST_F(KitCatches, SchemaDefaultsFailOwnSchema) {
  expect_caught("bad_defaults", "schema", "fail the schema");
  expect_passes("bad_defaults", "descriptor");
}

// The descriptor check on a descriptor that is wrong in memory (the static path).
TEST(KitCatchesStatic, DescriptorFields) {
  primgrasp::PluginDescriptor d;
  d.name = "Bad Name";
  d.version = "one";
  EXPECT_FALSE(pt::check_descriptor(&d).passed());  // and no factory
  primgrasp::PluginDescriptor abi;
  abi.abi_version = primgrasp::kPluginAbiVersion + 1;
  const pt::CheckResult r = pt::check_descriptor(&abi);
  ASSERT_EQ(r.failures.size(), 1u);  // the ABI is checked first and alone
  EXPECT_NE(r.failures[0].find("abi_version"), std::string::npos);
}

}  // namespace

namespace {
TEST(KitCatchesStatic, UndocumentedSchemaKey) {
  const pt::CheckResult r = pt::check_schema_documented(
      R"({"type": "object", "properties": {"a": {"type": "number", "default": 1}}})");
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_NE(r.failures[0].find("`a`"), std::string::npos);
}
}  // namespace
