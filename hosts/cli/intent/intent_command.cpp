// `primgrasp intent`: replays a trajectory through the intent tracker (docs/intent.md).
#include "intent/intent_command.h"

#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "intent/trajectory.h"
#include "primgrasp/error.h"
#include "primgrasp/intent.h"
#include "primgrasp/io.h"
#include "primgrasp/output.h"
#include "primgrasp/registry.h"
#include "standard_output.h"

namespace primgrasp::cli {
namespace {

using nlohmann::json;

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

json grasp_ref(const IntentCandidate& c) {
  return json{{"object", c.object}, {"grasp", c.grasp}};
}

std::string label(const IntentCandidate& c) {
  return std::to_string(c.object) + ":" + std::to_string(c.grasp);
}

// The whole trajectory checked before anything is written, as the tracker will see it (the
// same checks, on no candidates): a bad row or a rejected pose then fails with no output at all,
// while the run itself streams. Returns the last sample, its orientation normalised.
EndEffectorSample check_trajectory(const std::string& path,
                                   const std::shared_ptr<const IntentScorer>& scorer) {
  IntentTracker checker(std::vector<IntentCandidate>{}, scorer);
  TrajectoryReader reader(path);
  TrajectorySample ts;
  EndEffectorSample last;
  std::string why;
  while (reader.next(&ts)) {
    if (!checker.update(ts.sample, &why)) {
      throw InputError("trajectory '" + path + "' line " + std::to_string(ts.line) +
                       ": sample rejected: " + why);
    }
    last = ts.sample;
  }
  // Through the largest component, as the tracker does: no overflow for 1e200.
  const double largest = last.orientation.coeffs().cwiseAbs().maxCoeff();
  last.orientation.coeffs() /= largest;
  last.orientation.normalize();
  return last;
}

// One step of the JSON output.
json step_json(const IntentTracker& tracker, double t) {
  json confidences = json::array();
  for (std::size_t i = 0; i < tracker.size(); ++i) {
    const IntentCandidate& c = tracker.candidate(i);
    confidences.push_back(
        json{{"object", c.object}, {"grasp", c.grasp}, {"value", tracker.confidences()[i]}});
  }
  const int best = tracker.best();
  return json{{"t", t},
              {"confidences", std::move(confidences)},
              {"best", best < 0 ? json(nullptr) : grasp_ref(tracker.candidate(best))}};
}

std::string step_line(const IntentTracker& tracker, double t) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << t;
  for (double v : tracker.confidences()) out << "\t" << std::setprecision(4) << v;
  const int best = tracker.best();
  out << "\t" << (best < 0 ? std::string("-") : label(tracker.candidate(best))) << "\t"
      << std::setprecision(3) << tracker.certainty() << "\n";
  return out.str();
}

}  // namespace

int run_intent(const IntentArgs& args) {
  PluginRegistry registry;
  const IntentConfig config = load_intent_config(args.config, registry, args.scorer);
  const auto scorer =
      make_intent_scorer(registry, config.scorer, config.scorer_config, config.source);
  const Detection detection = read_detection(args.detection);
  const EndEffectorSample last = check_trajectory(args.trajectory, scorer);

  IntentTracker tracker(detection, scorer, config.tracker);
  std::unique_ptr<OutputFile> file;
  if (!args.output.empty()) {
    file = std::make_unique<OutputFile>(args.output);
    file->write("{\n  \"steps\": [");
  }
  // Steps are written as they come: neither the JSON nor the table is kept whole in memory.
  StdoutStream out;
  if (!args.quiet) {
    out.add("# scorer " + config.scorer + ", " + std::to_string(tracker.size()) +
            " candidate grasps (object:grasp)\nt");
    for (const IntentCandidate& c : tracker.candidates()) out.add("\t" + label(c));
    out.add("\tbest\tcertainty\n");
  }
  TrajectoryReader reader(args.trajectory);
  TrajectorySample ts;
  std::string why;
  for (bool first = true; reader.next(&ts); first = false) {
    if (!tracker.update(ts.sample, &why)) {  // checked above; only a file changed meanwhile
      throw InputError("trajectory '" + args.trajectory + "' line " + std::to_string(ts.line) +
                       ": sample rejected: " + why);
    }
    if (file) file->write((first ? "\n    " : ",\n    ") + step_json(tracker, ts.sample.t).dump());
    if (!args.quiet) out.add(step_line(tracker, ts.sample.t));
  }

  json selected = nullptr, deltas = nullptr;
  std::ostringstream final_line;
  if (tracker.best() < 0) {
    final_line << "selected: none (the detection has no candidate grasp)\n";
  } else {
    const IntentCandidate& g = tracker.candidate(tracker.best());
    // Table VI: g* against the final end-effector pose g_h; angles of R_h^T R_g*.
    const Eigen::Vector3d rpy =
        roll_pitch_yaw_difference(last.orientation, g.orientation) * kRadToDeg;
    const double dt_cm = 100.0 * (g.position - last.position).norm();
    selected = grasp_ref(g);
    deltas = json{{"dR_deg", rpy.x()}, {"dP_deg", rpy.y()}, {"dY_deg", rpy.z()}, {"dT_cm", dt_cm}};
    final_line << std::fixed << std::setprecision(2) << "selected: object " << g.object << " grasp "
               << g.grasp << " (certainty " << tracker.certainty() << "); dR " << rpy.x()
               << " deg, dP " << rpy.y() << " deg, dY " << rpy.z() << " deg, dT " << dt_cm
               << " cm\n";
  }
  if (file) {
    file->write("\n  ],\n  \"selected\": " + selected.dump() + ",\n  \"deltas\": " + deltas.dump() +
                "\n}\n");
    file->commit();
  }
  out.add(final_line.str());
  out.flush();
  return 0;
}

}  // namespace primgrasp::cli
