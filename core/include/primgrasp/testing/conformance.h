// primgrasp/testing/conformance.h -- the checks every plugin must pass, as GoogleTest tests.
//
// Installed with the compiled library primgrasp::conformance (libprimgrasp_conformance.a),
// which holds the checks and brings GoogleTest and primgrasp::core along; valijson stays inside
// the library. A plugin's test links that one target and compiles in seconds; see
// docs/writing-plugins.md ("Conformance"). Plugins are run BY NAME through a PluginRegistry
// (files found on its search path, or descriptors registered with add_static()).
//
// Two layers:
// - check_*() functions return a CheckResult (the list of violations) and never fail a test
//   themselves, so a "test of the test" can assert that a broken plugin is caught;
// - register_conformance_tests() turns a list of PluginCase (one per plugin, e.g. read from a
//   YAML or JSON file) into GoogleTest tests "Conformance_<name>.<check>", registered at run
//   time with ::testing::RegisterTest. Call it from main() before RUN_ALL_TESTS().
//
// Checks of a primitive plugin (run_check names): descriptor, schema, samples, deterministic,
// degenerate, thread_safety. Of a grasp strategy: the same six, its samples fitted by the
// primitive the case names and grasped by the strategy alone, plus labels and invalid_models.
// Of a robot adapter: descriptor, schema, grasps, deterministic, degenerate, thread_safety.
// What each asserts is written above its check_*() function.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "primgrasp/grasp_strategy.h"
#include "primgrasp/plugin.h"
#include "primgrasp/primitive.h"
#include "primgrasp/registry.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/testing/shapes.h"
#include "primgrasp/types.h"

namespace primgrasp::testing {

// ---- results ----------------------------------------------------------------------------------

struct CheckResult {
  std::vector<std::string> failures;  // one line per violation; empty when the check passed
  bool passed() const { return failures.empty(); }
  void fail(std::string what) { failures.push_back(std::move(what)); }
  void merge(const CheckResult& other, const std::string& context = "") {
    for (const std::string& f : other.failures) failures.push_back(context + f);
  }
  std::string message() const {
    std::string m;
    for (const std::string& f : failures) m += "  - " + f + "\n";
    return m;
  }
};

// ---- what a plugin is tested on -----------------------------------------------------------------

// One sample cluster: shape "sphere" (center, radius), "cylinder" (center, axis, radius,
// height), "box" (center, size, yaw_deg) or "ellipsoid" (center, semi_axes, yaw_deg), sampled
// as a 2.5D view (primgrasp/testing/shapes.h) with `spacing`, `noise`, `seed`.
struct Sample {
  std::string shape = "sphere";
  Eigen::Vector3d center{0.0, 0.0, 0.05};
  double radius = 0.04;
  double height = 0.1;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d size{0.06, 0.1, 0.15};
  Eigen::Vector3d semi_axes{0.05, 0.04, 0.03};
  double yaw_deg = 0.0;
  shapes::Sampling sampling;

  std::string describe() const {
    std::ostringstream s;
    s << shape << " at (" << center.transpose() << ")";
    return s.str();
  }

  Cluster cluster() const {
    const Eigen::Matrix3d r = shapes::yaw_rotation(yaw_deg * M_PI / 180.0);
    if (shape == "sphere") return shapes::sphere(center, radius, sampling);
    if (shape == "cylinder") return shapes::cylinder(center, axis, radius, height, sampling);
    if (shape == "box") return shapes::box(center, r, size, sampling);
    if (shape == "ellipsoid") return shapes::ellipsoid(center, r, semi_axes, sampling);
    throw std::invalid_argument("conformance sample: unknown shape '" + shape +
                                "', expected sphere, cylinder, box or ellipsoid");
  }
};

struct Tolerances {
  // Largest distance of a grasp point g_p from the axis-aligned bounding box of the cluster, m.
  // A grasp point lies on the primitive's surface, which the 2.5D view may not cover (the far
  // side of a box), so a plugin may need up to its object's depth here.
  double grasp_distance = 0.01;
  double rotation = 1e-6;  // max |R^T R - I| entry and |det R - 1| of every pose
  double length = 1e-6;    // m: | |g1 - g2| - Omega |, |(g1 + g2)/2 - g'_p|, ...
  // m: the median Primitive::surface_distances of a good sample's inliers (they lie on the
  // fitted surface, up to the plugin's inlier distance).
  double surface_distance = 0.01;
};

// What turns a fitted model into grasps in a primitive's checks: the robot and the grasp
// strategies, run in order, their grasps and missing groups appended (as the detector does).
// A primitive's case: the strategies of its type; a grasp strategy's case: that one alone.
struct Grasping {
  const RobotAdapter* robot = nullptr;
  std::vector<const GraspStrategy*> strategies;
};

// Everything the kit needs about one plugin.
struct PluginCase {
  PluginKind kind = PluginKind::kPrimitive;
  std::string name;
  nlohmann::json config = nlohmann::json::object();  // overrides of the schema defaults
  std::vector<Sample> samples;                       // good clusters (primitives)
  Tolerances tolerances;
  std::string robot = "parallel_gripper";  // adapter for a primitive's grasps
  nlohmann::json robot_config = nlohmann::json::object();
  std::uint64_t seed = 42;
  int threads = 2;
  bool expect_grasps = true;  // each sample must yield at least one grasp
  // Degenerate cases ("coplanar", ...) this plugin may fit by design; an ok fit there must
  // still give a valid model and valid grasps. Say why next to the entry.
  std::vector<std::string> degenerate_may_fit;
  // A primitive: the grasp strategies for its grasps, in order; empty: the default of its type
  // in DeploymentConfig::strategies (none for a type without one: no grasps are checked).
  std::vector<std::string> strategies;
  // A grasp strategy: the primitive plugin that fits its samples, and that plugin's overrides.
  std::string primitive;
  nlohmann::json primitive_config = nlohmann::json::object();
};

Sample sample_from_json(const nlohmann::json& j);

// One entry of the case list: {name, kind: primitive|robot, config, samples: [...],
// tolerances: {grasp_distance, rotation, length, surface_distance}, robot, robot_config, seed,
// threads, expect_grasps, strategies, primitive, primitive_config}. Throws std::invalid_argument
// naming the key.
PluginCase case_from_json(const nlohmann::json& j);

// {"plugins": [case, ...]} (or a bare array).
std::vector<PluginCase> cases_from_json(const nlohmann::json& doc);

// ---- schema ------------------------------------------------------------------------------------

// `value` with every missing key that the schema gives a default (recursively into objects;
// an object-typed property without a default is filled from its own properties).
nlohmann::json fill_schema_defaults(nlohmann::json value, const nlohmann::json& schema);

// Validates `value` against a draft-7 `schema`; each valijson error becomes one failure.
CheckResult validate_against(const nlohmann::json& schema, const nlohmann::json& value);

// The config a factory receives: schema defaults under `overrides`, validated. Throws
// std::invalid_argument when the schema or the result is invalid.
nlohmann::json plugin_config(const std::string& schema_text, const nlohmann::json& overrides);

// Schema: parses as JSON, is an object, is a valid draft-7 schema, the filled-in defaults (of
// an empty subtree) pass it; a primitive's
// schema declares a `band` property whose default is [lo, hi] with 0 <= lo < hi <= 1.
// Every top-level key has a description (check_schema_documented()).
CheckResult check_schema(const std::string& schema_text, PluginKind kind);

// Every top-level property has a `description`, as docs/writing-plugins.md asks, since
// `primgrasp config default` prints them (part of check_schema()).
CheckResult check_schema_documented(const std::string& schema_text);

// Descriptor: the ABI version first, then the kind, a name [a-z0-9_]+, a version x.y.z, the
// factory of its kind (and only that one), schema text present.
CheckResult check_descriptor(const PluginDescriptor* d);

// The same on what the registry reports after loading (it has run its own checks already).
CheckResult check_descriptor(const PluginInfo& info, PluginKind kind, const std::string& name);

// ---- poses and grasps --------------------------------------------------------------------------

// A pose: finite, bottom row (0 0 0 1), rotation orthonormal and right-handed (det = +1).
CheckResult check_pose(const Eigen::Matrix4d& pose, double tol);

// One grasp from a robot adapter: poses valid; points finite; pose origin at g_p; pre_grasp has
// the pose's rotation and lies behind g_p along -approach; |g1 - g2| = Omega with g'_p their
// midpoint (the fingers straddle g'_p); object_width <= Omega when fits_gripper; score in [0, 1].
CheckResult check_grasp(const Grasp& g, const RobotAdapter& robot, const Tolerances& tol);

// ---- primitives --------------------------------------------------------------------------------

// A fit that reports ok: model type == type(), every parameter finite, inliers valid indices,
// rmse finite and >= 0.
CheckResult check_model(const FitResult& fit, const Primitive& primitive, const Cluster& cluster);

struct Outcome {
  FitResult fit;
  std::vector<Grasp> grasps;
  std::vector<MissingGrasp> missing;  // GraspSet::missing
  std::string error;                  // what was thrown, if anything
};

// The groups a strategy did not make: each label [a-z0-9_]+ and listed once, never also a
// made grasp's label; each message one non-empty line. When the model was ok and no grasp was
// made, at least one group says why.
CheckResult check_missing_grasps(const std::vector<Grasp>& grasps,
                                 const std::vector<MissingGrasp>& missing);

Outcome run_primitive(const Primitive& p, const Grasping& grasping, const Cluster& c,
                      std::uint64_t seed);

// A good sample: the band is 0 <= lo < hi <= 1; the fit is ok and valid (check_model); a
// compared fit completed equals the plain fit; fit_into and surface_distances_into write over
// stale buffers; the surface distances and the grasps are valid (the detail:: checks above),
// and so are the groups not made (check_missing_grasps).
CheckResult check_sample(const Primitive& p, const Grasping& grasping, const Cluster& c,
                         const PluginCase& pc);

// Same cluster and seed twice (and a copy of the cluster): bit-identical fit and grasps, the
// same groups missing for the same reasons.
CheckResult check_deterministic(const Primitive& p, const Grasping& grasping, const Cluster& c,
                                std::uint64_t seed);

struct DegenerateCase {
  std::string name;
  Cluster cluster;
};

std::vector<DegenerateCase> degenerate_cases();

// Degenerate clusters (empty, 3 points, collinear, coplanar, NaN-containing points): the fit
// never throws and returns a non-ok status with a message. For a case in `may_fit` an ok fit
// is allowed if its model, grasps and missing groups are valid. Either way fit_into over a stale
// result leaves nothing of it: the result equals a fit into a new one, field for field.
CheckResult check_degenerate(const Primitive& p, const Grasping& grasping, std::uint64_t seed,
                             const std::vector<std::string>& may_fit = {},
                             const Tolerances& tol = {});

// Runs `fn(i)` for i in [0, n) from `threads` threads at once, each thread over all i.
std::vector<std::vector<std::string>> run_concurrently(
    int threads, std::size_t n, const std::function<std::string(std::size_t)>& fn);

// Const calls from `threads` threads at once (each over every sample) give the serial results.
CheckResult check_thread_safe(const Primitive& p, const Grasping& grasping,
                              const std::vector<Cluster>& clusters, std::uint64_t seed,
                              int threads);

// ---- grasp strategies --------------------------------------------------------------------------

// labels(type) is a non-empty list of distinct [a-z0-9_]+ labels, and every grasp and missing
// group the strategy gives on `clusters` (fitted by `p`, of that type) has one of them.
CheckResult check_strategy_labels(const Primitive& p, const GraspStrategy& s,
                                  const RobotAdapter& robot, const std::vector<Cluster>& clusters,
                                  std::uint64_t seed);

// Models of `type` the strategy cannot use (no parameters, NaN parameters, a fitted model with
// one parameter dropped or emptied): no throw, every grasp made has finite points and pose, and
// an input without grasps lists at least one missing group (check_missing_grasps).
CheckResult check_strategy_invalid_models(const Primitive& p, const GraspStrategy& s,
                                          const RobotAdapter& robot, const Cluster& sample,
                                          std::uint64_t seed);

// ---- robot adapters ----------------------------------------------------------------------------

// Requests a strategy may send: top/side/pinch, an oblique approach, a closing direction that
// is not quite orthogonal to the approach, and an object wider than most grippers.
std::vector<GraspRequest> robot_requests();

// The hand volume: finite boxes of positive size, approach and closing unit and orthogonal,
// the fingers' inner faces Omega apart along the closing direction and centred on the approach
// axis, finger_travel in [0, Omega / 2], a positive closing force.
CheckResult check_robot_hand(const RobotAdapter& robot, const Tolerances& tol);

// Every request: check_grasp, plus g'_p = g_p + finger_offset * approach, g2 - g1 along the
// closing direction orthogonalised against the approach, a pose column along +/-approach and
// one along +/-closing, fits_gripper == (min_opening <= width <= max_opening or width NaN); and
// check_robot_hand.
CheckResult check_robot_grasps(const RobotAdapter& robot, const Tolerances& tol);

CheckResult check_robot_deterministic(const RobotAdapter& robot);

// Degenerate requests (NaN g_p, zero or NaN approach, closing parallel to or zero, NaN width):
// no throw, the pose still finite, orthonormal and right-handed, and a grasp at a non-finite
// g_p is not usable (fits_gripper false) -- the adapter's equivalent of a non-ok status.
CheckResult check_robot_degenerate(const RobotAdapter& robot, const Tolerances& tol);

CheckResult check_robot_thread_safe(const RobotAdapter& robot, int threads);

namespace detail {
// Shared by the descriptor checks of every kind (also intent_conformance.h): false, with the
// failure recorded, when `d` is null or has another ABI version.
bool descriptor_readable(const PluginDescriptor* d, CheckResult& r);
// Name [a-z0-9_]+ and version x.y.z.
void check_descriptor_name_version(const PluginDescriptor& d, CheckResult& r);
}  // namespace detail

// ---- by name, through a registry --------------------------------------------------------------

std::vector<std::string> check_names(PluginKind kind);

// Runs one named check of `pc` on the plugin the registry finds by name. Loading or creating
// the plugin failing (a throw) is reported as a failure of the check, never thrown.
CheckResult run_check(const PluginRegistry& registry, const PluginCase& pc,
                      const std::string& check);

// Registers the tests "<prefix>_<name>.<check>" for every case. The registry (with its search
// path or static descriptors already set up) is shared by the tests.
void register_conformance_tests(std::shared_ptr<const PluginRegistry> registry,
                                const std::vector<PluginCase>& cases,
                                const std::string& prefix = "Conformance",
                                const char* file = __FILE__, int line = __LINE__);

// A statically linked plugin: the descriptor's own checks (ABI first, factory, name), then
// add_static() to a fresh registry and the same tests as a loaded file.
void register_static_conformance_tests(const PluginDescriptor* descriptor, PluginCase pc,
                                       const std::string& prefix = "ConformanceStatic");

}  // namespace primgrasp::testing
