// The evaluation suite (`primgrasp eval ...`, docs/eval.md): the catalogue of household objects,
// classification (Table V), grasp pose error (Table VI), labelled real scenes (mOSD), the report.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "primgrasp/cloud.h"
#include "primgrasp/types.h"

namespace primgrasp::eval {

// One catalogue entry (hosts/cli/eval/catalogue.yaml, schemas/catalogue.schema.json).
struct CatalogueEntry {
  std::string name;
  std::string category;
  std::string expected;            // sphere | cylinder | box | other (the paper's convention)
  std::string source;              // where the size comes from
  std::vector<std::string> poses;  // upright, lateral
  bool ideal_grasps = true;        // false: the truth's ideal primitive is not the shape
  nlohmann::json object;           // scene-object snippet (docs/synth.md), without position
  int line = 0;                    // line in the catalogue file, for messages
};

struct Catalogue {
  std::string path;
  std::vector<CatalogueEntry> entries;
};

// Parses and validates a catalogue; throws ConfigError (file:line, key).
Catalogue load_catalogue(const std::string& path);

// Where the installed data files are: DATADIR/primgrasp (share/primgrasp) found relative to the
// running executable, so that a moved install keeps working. The build tree has the same layout
// (build/share/primgrasp beside build/bin and build/tests).
std::string installed_data_dir();
// The commit of the git repository that holds `dir` ("unknown" outside one) and whether its
// tracked files have uncommitted changes: what a generated report records about its tree.
struct RepositoryState {
  std::string commit;
  bool dirty = false;
};
RepositoryState repository_state(const std::string& dir);
// Default paths, overridable on the command line: the catalogue installed with the CLI
// (DATADIR/primgrasp/eval/catalogue.yaml), and the data directory the mesh and scene paths are
// relative to: $PRIMGRASP_DATA_DIR, else DATADIR/primgrasp/data (in the build tree a link to
// ../shared/data; an install has none unless the user puts it there).
std::string default_catalogue_path();
std::string default_data_dir();

// One rendered view of an entry: pose, yaw, run.
struct ViewSpec {
  const CatalogueEntry* entry = nullptr;
  std::string pose;
  double yaw_deg = 0.0;
  int run = 0;
  unsigned seed = 1;
};

// The scene YAML of one view: the entry alone at look_at [0, 0], the paper's sensor set-up.
// Mesh files are resolved against `data_dir`. Returns an empty string and sets `skip_reason`
// when the entry cannot be rendered (mesh file missing).
std::string scene_yaml_for(const ViewSpec& view, const std::string& data_dir,
                           std::string& skip_reason);

// Per-view result of the catalogue run.
struct GraspError {
  std::string label;
  double d_roll_deg = 0, d_pitch_deg = 0, d_yaw_deg = 0, d_t_cm = 0;
  bool flipped = false;  // the 180 deg turn about the approach axis was applied
};
struct ViewResult {
  std::string object, category, expected, pose;
  double yaw_deg = 0;
  int run = 0;
  unsigned seed = 0;
  std::string detected = "missed";  // primitive type, "none" (no primitive) or "missed"
  double delta = kNaN;
  int truth_points = 0;                     // pixels of the object in the rendered cloud
  int matched_points = 0;                   // of those, in the matched detected object
  std::vector<GraspError> grasps;           // matched by label (correct class only)
  std::vector<std::string> ideal_missing;   // ideal labels with no detected grasp
  std::vector<std::string> detected_extra;  // detected labels with no ideal grasp
  double detect_ms = 0;
  bool ideal_grasps = true;  // of the catalogue entry
};

struct CatalogueRunOptions {
  std::string catalogue;
  std::string data_dir;
  std::string config;  // deployment YAML; empty = defaults
  int runs = 10;
  int threads = 2;
  std::vector<std::string> only;  // object names; empty = all
  std::vector<double> yaws{0, 45, -45, 90};
  bool grasps = true;
  bool quiet = false;
};
struct CatalogueRun {
  std::vector<ViewResult> views;
  std::vector<std::string> skipped;  // "name: reason"
  int entries = 0;
  double wall_s = 0;
};
CatalogueRun run_catalogue(const CatalogueRunOptions& options);

// Ideal grasps from the ground truth: the true shape as a PrimitiveModel of the same plugin
// (in the detection's base frame), run through that plugin's grasp strategy and robot adapter.
// `truth_to_base` maps the truth's base frame to the detection's base frame.
bool ideal_model(const nlohmann::json& truth_object, const Eigen::Matrix4d& truth_to_base,
                 const Eigen::Vector3d& sensor_in_base, PrimitiveModel& model, Cluster& cluster,
                 std::string& why);
// Error of a detected grasp against the ideal one: RPY (x-y-z, R = Rz Ry Rx) of
// R_ideal^T R_detected, with the detected pose turned 180 deg about its approach axis when that
// gives the smaller rotation angle; dT = |t_detected - t_ideal|.
GraspError grasp_error(const Grasp& ideal, const Grasp& detected,
                       const Eigen::Vector3d& approach_tool);

// Summaries.
struct ClassRow {
  std::string object, category, expected;
  int poses = 0, sphere = 0, cylinder = 0, box = 0, none = 0;
  double percent_correct = kNaN;  // NaN for "other"
};
std::vector<ClassRow> class_table(const std::vector<ViewResult>& views);
struct Accuracy {
  int counted = 0, correct = 0;
  double percent = kNaN;
  double worst_percent = kNaN;
  std::string worst_object;
};
Accuracy overall_accuracy(const std::vector<ClassRow>& rows);
// confusion[expected][detected] with expected in {sphere, cylinder, box, other}, detected in
// {sphere, cylinder, box, none} ("missed" counts as none).
std::vector<std::vector<int>> confusion(const std::vector<ViewResult>& views);
inline const std::vector<std::string>& expected_classes() {
  static const std::vector<std::string> v{"sphere", "cylinder", "box", "other"};
  return v;
}
inline const std::vector<std::string>& detected_classes() {
  static const std::vector<std::string> v{"sphere", "cylinder", "box", "none"};
  return v;
}

struct Stat {
  int n = 0;
  double mean = kNaN, stderr_ = kNaN;
};
Stat stat_of(const std::vector<double>& values);
struct GraspRow {
  std::string object;
  int grasps = 0, missing = 0, extra = 0;
  Stat d_roll, d_pitch, d_yaw, d_t;  // of |dR|, |dP|, |dY| (deg), dT (cm)
};
std::vector<GraspRow> grasp_table(const std::vector<ViewResult>& views);  // last row "all"

// mOSD scenes.
struct SceneObjectResult {
  int id = 0;  // label / 10
  int points = 0;
  bool touching = false;  // within the clustering tolerance of another labelled object
  double best_iou = 0;
  bool segmented = false;  // best IoU >= 0.5
  std::string detected;    // primitive of the best match, "none" or "missed"
};
struct SceneResult {
  std::string file;
  std::string expect;  // box | cylinder | "" (no class check)
  bool plane_found = false;
  double plane_precision = kNaN, plane_recall = kNaN;
  std::vector<SceneObjectResult> objects;
  int detected_objects = 0;
  double detect_ms = 0;
  // Segmentation against the labels (docs/eval.md): objects matched one-to-one at IoU >= 0.5,
  // objects split (>= 2 clusters with >= 10 % of its points each), objects sharing a cluster
  // with another (the cluster holds >= 10 % of each), and the clustering stage's time (the
  // workspace points and the segmenter), ms.
  int matched = 0, over_segmented = 0, under_segmented = 0;
  double clustering_ms = 0;
  Detection detection;
  PointCloud cloud;
};
struct SceneRunOptions {
  std::vector<std::string> files;
  std::string expect;  // overrides the subset from the file number
  std::string config;
  std::string segmenter;  // when not empty, replaces the config's segmenter (default settings)
  double iou = 0.5;
};
std::vector<SceneResult> run_scenes(const SceneRunOptions& options);
// The subset of an mOSD file name learnN.pcd: box (0-16), cylinder (33-44), else "".
std::string mosd_subset(const std::string& file);
// The group of an mOSD learn file for the segmentation table: boxes (0-16), stacked (17-24),
// occluded (25-32), cylindric (33-44); "" for other names. `number` gets N (-1 if none).
std::string mosd_group(const std::string& file, int* number = nullptr);

// JSON of the results.
nlohmann::json to_json(const ViewResult& v);
nlohmann::json to_json(const SceneResult& s);

// SVG pictures.
std::string confusion_svg(const std::vector<std::vector<int>>& matrix);
// The organized cloud as seen by the camera (pixel grid), coloured by detected object, with
// each primitive's outline and each grasp frame projected (intrinsics fx, fy, cx, cy).
std::string scene_svg(const PointCloud& cloud, const Detection& detection, const std::string& title,
                      double fx = 525, double fy = 525, double cx = 319.5, double cy = 239.5);

// A convex solid of a simulated frame: points on it (base frame) whose projection's hull is its
// silhouette, and its fill colour.
struct SvgSolid {
  std::vector<Eigen::Vector3d> points;
  std::string colour = "#999999";
  bool background = false;  // drawn before every other solid (a table)
};
// The solids seen from a pinhole camera at `camera_to_base` (intrinsics fx, fy, cx, cy), each
// drawn as its silhouette, farthest first, on a `width` x `height` px image (a larger fx, fy
// with cx, cy moved zooms in).
std::string solids_svg(const std::vector<SvgSolid>& solids, const Eigen::Matrix4d& camera_to_base,
                       const std::string& title, double fx = 525, double fy = 525,
                       double cx = 319.5, double cy = 239.5, int width = 640, int height = 480);
// A horizontal bar chart of percentages (0..100): one row per label, one bar per series.
struct BarSeries {
  std::string name, colour;
  std::vector<double> percent;  // per label; NaN: no bar
};
std::string bar_chart_svg(const std::vector<std::string>& labels,
                          const std::vector<BarSeries>& series, const std::string& title);

}  // namespace primgrasp::eval
