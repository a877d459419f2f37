// primgrasp/types.h -- value types of the detection pipeline.
//
// Frames: unless a field says otherwise, every position and direction is in the robot's base
// frame R_f of the paper (Sec. III): +Z up (normal of the support plane), +Y horizontal from the
// scene toward the sensor, +X = Y x Z. Units: metres and radians. See docs/frames.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "primgrasp/export.h"
#include "primgrasp/status.h"

namespace primgrasp {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One object's points after segmentation, outlier removal and MLS smoothing (Sec. III).
struct Cluster {
  int id = -1;                           // 0-based, in order of output
  std::vector<Eigen::Vector3d> points;   // base frame, metres; all finite
  std::vector<Eigen::Vector3d> normals;  // empty or one unit normal per point (base frame)
  std::vector<int> indices;              // per point, its index in the input cloud
};

// A closed or half-open interval of the paper's Delta (Eq. 5) that a primitive claims (Table I).
// The interval is (lo, hi]; when lo == 0 it is [0, hi].
struct Band {
  double lo = 0.0;
  double hi = 1.0;
  bool contains(double delta) const {
    return delta <= hi && (delta > lo || (lo == 0.0 && delta >= 0.0));
  }
};

// What a parameter's values are: their layout and unit (the detection's typed `parameters`,
// docs/cli.md). Positions and directions are in the base frame.
enum class ParamType {
  kValues,     // numbers of unstated meaning (what a plugin that types nothing writes)
  kLength,     // one number, m
  kLengths,    // several numbers, each m (e.g. a box's extents)
  kPoint,      // x, y, z, m
  kDirection,  // x, y, z of a unit vector, or 0 0 0 when there is none
  kRotation,   // 9 numbers, the rows of a 3x3 rotation matrix
  kBoolean,    // one number, 0 (false) or 1 (true)
  kCount,      // one integer >= 0
  // Integers >= 0: indices into Cluster::points as Primitive::fit returns them; in a Detection's
  // DetectedObject, indices into the input cloud (the detector maps them, docs/cli.md).
  kIndices,
};
// "values", "length", "lengths", "point", "direction", "rotation", "boolean", "count",
// "indices"
PRIMGRASP_EXPORT const char* to_string(ParamType type);
// The type whose to_string is `name`; false when none is.
PRIMGRASP_EXPORT bool param_type_from_string(std::string_view name, ParamType& type);
// "m" for kLength, kLengths, kPoint; "1" (dimensionless) for kDirection, kRotation; "" (none
// stated) for kValues, kBoolean, kCount, kIndices.
PRIMGRASP_EXPORT const char* unit_of(ParamType type);

// A named group of parameter values, e.g. {"center", {x, y, z}, kPoint} or {"radius", {r},
// kLength}.
struct NamedParam {
  std::string name;
  std::vector<double> values;
  ParamType type = ParamType::kValues;
};

// A fitted geometric primitive. The parameter names and layout are documented by each plugin
// (docs/primitives.md); all positions and directions are in the base frame.
struct PRIMGRASP_EXPORT PrimitiveModel {
  std::string type;                // plugin name: "sphere", "cylinder", "box", ...
  std::vector<NamedParam> params;  // in a stable, documented order
  std::vector<int> inliers;        // indices into Cluster::points
  double rmse = kNaN;              // root mean square point-to-surface distance of the inliers, m

  // The values of parameter `name`, or nullptr when absent.
  const std::vector<double>* find(std::string_view name) const;
  // Parameter `name` as a scalar / 3-vector; NaN when absent or of another size.
  double scalar(std::string_view name) const;
  Eigen::Vector3d vec3(std::string_view name) const;
  // Sets (or adds) parameter `name`, with its type.
  void set(const std::string& name, std::vector<double> values,
           ParamType type = ParamType::kValues);
  void set(const std::string& name, const Eigen::Vector3d& v, ParamType type = ParamType::kValues);
};

// Result of Primitive::fit. On failure `status` says why and `model` is unspecified.
struct FitResult {
  Status status;
  PrimitiveModel model;
};

enum class GraspKind { kTop, kSide, kPinch };
PRIMGRASP_EXPORT const char* to_string(GraspKind kind);  // "top", "side", "pinch"

// What a grasp strategy asks of the robot: a grasp point on the primitive (the paper's g_p,
// Tables II-IV), the direction in which the gripper approaches the object, and the direction
// along which the fingers close. The robot adapter turns it into g'_p, g1, g2 and a pose.
struct GraspRequest {
  GraspKind kind = GraspKind::kTop;
  std::string label;  // semantic group: "top", "side", "side_opposite_protrusion", ...
  Eigen::Vector3d g_p = Eigen::Vector3d::Zero();         // grasp point on the surface, base frame
  Eigen::Vector3d approach = -Eigen::Vector3d::UnitZ();  // unit, from the gripper into the object
  Eigen::Vector3d closing = Eigen::Vector3d::UnitX();    // unit, g1 -> g2 direction
  double object_width = kNaN;  // extent of the object between the fingers, m (NaN: unknown)
};

// What the detector's collision check found for one grasp (docs/frames.md, "Collision check"):
// the hand volume swept from the pre-grasp to the grasp against the scene.
struct GraspCollision {
  bool checked = false;        // false: not checked (collision.enabled false, or an old file)
  bool free = true;            // nothing below is hit
  bool support_plane = false;  // the hand reaches below the support plane
  bool own_object = false;     // the palm or a finger meets the object's own points
  std::vector<int> objects;    // ids of the other detected objects the hand meets, ascending
  bool unsegmented = false;    // it meets scene points that belong to no object
  // m, how far the hand moves from the pre-grasp along the approach before it first hits
  // something: the pre-grasp distance when free, 0 when the pre-grasp itself collides
  double travel = kNaN;
};

// A grasp candidate (Fig. 3 of the paper), ready as a motion-planning goal.
struct Grasp {
  GraspKind kind = GraspKind::kTop;
  std::string label;
  Eigen::Vector3d g_p = Eigen::Vector3d::Zero();         // end-effector position (Tables II-IV)
  Eigen::Vector3d g_p_offset = Eigen::Vector3d::Zero();  // g'_p: g_p moved by the finger offset
  Eigen::Vector3d g1 = Eigen::Vector3d::Zero();  // finger points, g'_p -/+ Omega/2 * closing
  Eigen::Vector3d g2 = Eigen::Vector3d::Zero();
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();       // tool frame in base frame
  Eigen::Matrix4d pre_grasp = Eigen::Matrix4d::Identity();  // pose backed off along the approach
  double object_width = kNaN;                               // m, as requested
  bool fits_gripper = true;  // object_width within the gripper's opening range
  double score = 1.0;        // in [0, 1]; 1 when the strategy does not rank its grasps
  GraspCollision collision;
  std::string strategy;  // the grasp strategy plugin that made it (empty in a schema < 1.4 file)
};

// Why a grasp strategy did not produce a grasp group it considered for a model. The codes are
// stable (they are the detection's `missing_grasps[].reason`, schemas/detection.schema.json);
// docs/writing-plugins.md says when each applies.
enum class MissingGraspReason {
  kWiderThanGripper,    // the object's extent across the fingers exceeds Omega
  kFaceNotFound,        // the face or side the group grasps was not among the fitted ones
  kDegenerateGeometry,  // the group's directions are undefined for this model (parallel axes)
  kInvalidModel,        // the model lacks a parameter the strategy needs, or it is not finite
  kRobotRefused,        // the robot adapter's grasp for the request was not finite
  kOther,               // none of the above; the message says why
};
// "wider_than_gripper", "face_not_found", "degenerate_geometry", "invalid_model",
// "robot_refused", "other"
PRIMGRASP_EXPORT const char* to_string(MissingGraspReason reason);
// The reason whose to_string is `code`; false when none is.
PRIMGRASP_EXPORT bool missing_grasp_reason_from_string(std::string_view code,
                                                       MissingGraspReason& reason);

// A grasp group that a strategy considered and did not produce, e.g. {"top", kFaceNotFound,
// "no fitted face within 25 deg of +Z"}.
struct MissingGrasp {
  std::string label;  // the semantic group, as a Grasp's label would be ("top", "side", ...)
  MissingGraspReason reason = MissingGraspReason::kOther;
  std::string message;  // one line for people, with the figures (m, degrees)
  // The grasp strategy plugin that considered it (empty: schema < 1.4). Initialised so that
  // {label, reason, message} stays a complete aggregate initialiser.
  std::string strategy = {};
};

// What GraspStrategy::generate returns: the grasps made, at most one per group, and the groups
// considered and not made, each label at most once and never also among the grasps.
struct GraspSet {
  std::vector<Grasp> grasps;
  std::vector<MissingGrasp> missing;
};

// Per-stage wall time in milliseconds, in pipeline order.
struct StageTiming {
  std::string stage;
  double ms = 0.0;
};

// The dominant support plane, in the input (camera) frame: normal . p + offset = 0, the normal
// pointing toward the sensor side.
struct SupportPlane {
  bool found = false;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double offset = 0.0;
  std::vector<int> inliers;  // indices into the input cloud
};

struct DetectedObject {
  int id = -1;
  std::vector<int> indices;    // into the input cloud (row-major if organized)
  std::size_t num_points = 0;  // points after outlier removal and smoothing
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // base frame
  double delta = kNaN;                                 // Eq. (5); NaN when not computed
  std::string band;  // the primitive whose Table I band holds delta
  // selection.method compare: per fitted candidate, the fraction of the cluster within
  // selection.fit_tolerance of its surface (-1: its fit failed); empty with method paper
  std::vector<std::pair<std::string, double>> explained;
  std::optional<PrimitiveModel> primitive;  // absent when no primitive was fitted
  std::string no_primitive_reason;          // non-empty exactly when `primitive` is absent
  std::vector<Grasp> grasps;
  // The grasp groups the strategies considered and did not make, with why (empty when they made
  // every one, or when there is no primitive: no_primitive_reason says why then).
  std::vector<MissingGrasp> missing_grasps;
  // Indices into `grasps`, best first (docs/frames.md, "Grasp order"): collision-free grasps
  // that fit the gripper first, then in the order the strategies made them (the config's
  // order of strategies, then each strategy's own); a robot takes the first.
  std::vector<int> grasp_order;
};

struct InputInfo {
  std::string path;
  std::size_t points = 0;
  bool organized = false;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};

struct Provenance;  // primgrasp/provenance.h

// All objects of one frame.
struct Detection {
  InputInfo input;
  Eigen::Matrix4d camera_to_base = Eigen::Matrix4d::Identity();  // input coords -> base frame
  std::string frame_source;  // "support_plane", "camera_to_base" or "camera_axes"
  SupportPlane support_plane;
  std::vector<DetectedObject> objects;
  std::vector<StageTiming> timing_ms;
  double total_ms = 0.0;
  // What produced it (the Detector's, shared by its detections; null when read from a
  // detection without it, schema 1.0).
  std::shared_ptr<const Provenance> provenance;
};

}  // namespace primgrasp
