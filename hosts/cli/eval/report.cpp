// The eval commands' outputs: text tables, JSON/CSV, docs/results.md (docs/eval.md).
#include <sys/resource.h>
#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "eval.h"
#include "eval_command.h"
#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/error.h"
#include "primgrasp/io.h"
#include "primgrasp/registry.h"
#include "viewer.h"

namespace primgrasp::eval {
namespace {

std::string f(double v, int precision = 1) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}
std::string pm(const Stat& s, int precision = 2) {
  if (s.n == 0) return "n/a";
  return f(s.mean, precision) + " ± " + f(s.stderr_, precision);
}

void ensure_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("cannot create output directory '" + dir + "': " + ec.message());
}
std::string join(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

// Points drawn at most in a report's 3-D pages: each page is three.js (0.9 MB) plus 8 bytes a
// point, so 20000 points keep a page near 1 MB.
constexpr std::size_t kPagePoints = 20000;

// For a few mOSD scenes, a picture (SVG) and a 3-D page (viewer.h) of the detection; returns
// their names without extension ("scene_learn0").
std::vector<std::string> write_scene_pictures(const std::vector<SceneResult>& scenes,
                                              const std::string& assets) {
  std::vector<std::string> names;
  PluginRegistry registry;
  for (const SceneResult& s : scenes) {
    const std::string stem = std::filesystem::path(s.file).stem().string();
    if (stem != "learn0" && stem != "learn16" && stem != "learn33" && stem != "learn42") continue;
    const std::string name = "scene_" + stem;
    write_file_atomic(
        join(assets, name + ".svg"),
        scene_svg(s.cloud, s.detection,
                  stem + ".pcd: camera view, detected clusters, fitted primitives, grasp frames"));
    viewer::ViewOptions options;
    options.max_points = kPagePoints;
    options.title = stem + ".pcd";
    std::string why;
    options.hand = viewer::provenance_hand(s.detection, registry, &why);
    if (options.hand) options.hand_source = why;
    viewer::write_view(join(assets, name + ".html"),
                       viewer::view_html(s.detection, &s.cloud, options));
    names.push_back(name);
  }
  return names;
}

// Touching objects, clustered by each in-tree segmenter (the default config with only
// `segmenter` changed): one picture per (scene, segmenter), clusters coloured. The scenes are
// those where the two differ most: stacked boxes (learn21), an occluded pair (learn25), cans
// that touch (learn42), and learn39, where lccp cuts background clutter into more clusters. Returns
// the markdown table that shows them side by side; empty when none of the scenes was run.
std::string write_segmenter_pictures(const std::vector<SceneResult>& scenes,
                                     const std::string& assets) {
  const std::vector<std::string> segmenters{"euclidean", "lccp"};
  std::ostringstream md;
  for (const SceneResult& s : scenes) {
    const std::string stem = std::filesystem::path(s.file).stem().string();
    if (stem != "learn21" && stem != "learn25" && stem != "learn39" && stem != "learn42") continue;
    md << "| " << stem << " |";
    for (const std::string& name : segmenters) {
      PluginRegistry registry;
      const DeploymentConfig config =
          load_config_string("segmenter: " + name + "\n", "segmenter " + name, registry);
      const Detection d = Detector(config, registry).detect(s.cloud, s.file);
      const std::string file = "segments_" + stem + "_" + name + ".svg";
      write_file_atomic(join(assets, file),
                        scene_svg(s.cloud, d,
                                  stem + ".pcd, segmenter " + name + ": " +
                                      std::to_string(d.objects.size()) + " clusters"));
      md << " ![" << stem << " " << name << "](results/" << file << ") |";
    }
    md << "\n";
  }
  if (md.str().empty()) return "";
  return "| scene | euclidean | lccp |\n|---|---|---|\n" + md.str();
}

std::string classify_markdown(const CatalogueRun& run, int runs) {
  const auto rows = class_table(run.views);
  const Accuracy a = overall_accuracy(rows);
  std::ostringstream s;
  s << "| object | category | expected | #poses | #cylinder | #sphere | #box | #none | % correct "
       "|\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  for (const ClassRow& r : rows) {
    s << "| " << r.object << " | " << r.category << " | " << r.expected << " | " << r.poses << " | "
      << r.cylinder << " | " << r.sphere << " | " << r.box << " | " << r.none << " | "
      << (r.expected == "other" ? "(not counted)" : f(r.percent_correct)) << " |\n";
  }
  s << "\nOverall: **" << f(a.percent, 2) << " %** correct over " << a.counted << " object poses ("
    << a.correct << " correct; " << runs << " noisy runs per pose and yaw); "
    << "worst object type: " << a.worst_object << " " << f(a.worst_percent) << " %.\n";
  if (!run.skipped.empty()) {
    s << "\nSkipped entries (" << run.skipped.size() << "):\n\n";
    for (const std::string& k : run.skipped) s << "- " << k << "\n";
  }
  return s.str();
}

std::string grasps_markdown(const CatalogueRun& run) {
  std::ostringstream s;
  s << "| object | #grasps | \\|δR\\| deg | \\|δP\\| deg | \\|δY\\| deg | δT cm | ideal label "
       "missing | extra detected label |\n"
       "|---|---|---|---|---|---|---|---|\n";
  for (const GraspRow& r : grasp_table(run.views)) {
    const bool all = r.object == "all";
    const std::string b = all ? "**" : "";
    s << "| " << b << r.object << b << " | " << r.grasps << " | " << pm(r.d_roll) << " | "
      << pm(r.d_pitch) << " | " << pm(r.d_yaw) << " | " << pm(r.d_t) << " | " << r.missing << " | "
      << r.extra << " |\n";
  }
  return s.str();
}

// Per mOSD group, then the even- and odd-numbered scenes: recall of the labelled objects
// matched one-to-one, precision of the clusters, over- and under-segmentation rates, the
// clustering stage's time.
std::string segmentation_markdown(const std::vector<SceneResult>& scenes) {
  struct Row {
    int scenes = 0, objects = 0, matched = 0, clusters = 0, over = 0, under = 0;
    double ms = 0, max_ms = 0;
  };
  const std::vector<std::string> names{
      "boxes", "stacked", "occluded", "cylindric", "all", "even (development)", "odd (held-out)"};
  std::map<std::string, Row> rows;
  for (const SceneResult& r : scenes) {
    int number = -1;
    const std::string group = mosd_group(r.file, &number);
    std::vector<std::string> in{"all"};
    if (!group.empty()) in.push_back(group);
    if (number >= 0) in.push_back(number % 2 ? "odd (held-out)" : "even (development)");
    for (const std::string& k : in) {
      Row& w = rows[k];
      ++w.scenes;
      w.objects += static_cast<int>(r.objects.size());
      w.matched += r.matched;
      w.clusters += r.detected_objects;
      w.over += r.over_segmented;
      w.under += r.under_segmented;
      w.ms += r.clustering_ms;
      w.max_ms = std::max(w.max_ms, r.clustering_ms);
    }
  }
  auto rate = [](int a, int b) { return b ? f(static_cast<double>(a) / b, 3) : std::string("-"); };
  std::ostringstream s;
  s << "| scenes | files | labelled objects | recall (1:1, IoU >= 0.5) | precision | "
       "over-segmented | under-segmented | clustering ms (mean / max) |\n"
       "|---|---|---|---|---|---|---|---|\n";
  for (const std::string& k : names) {
    if (!rows.count(k)) continue;
    const Row& w = rows[k];
    s << "| " << k << " | " << w.scenes << " | " << w.objects << " | " << rate(w.matched, w.objects)
      << " (" << w.matched << ") | " << rate(w.matched, w.clusters) << " (" << w.clusters
      << " clusters) | " << rate(w.over, w.objects) << " | " << rate(w.under, w.objects) << " | "
      << f(w.ms / w.scenes, 1) << " / " << f(w.max_ms, 1) << " |\n";
  }
  return s.str();
}

// The per-subset segmentation table (segmentation_markdown) of each in-tree segmenter on the
// report's scenes, the config otherwise unchanged.
std::string segmenter_tables_markdown(const SceneRunOptions& scenes) {
  std::ostringstream md;
  for (const char* name : {"euclidean", "lccp"}) {
    SceneRunOptions o = scenes;
    o.segmenter = name;
    md << "`segmenter: " << name << "`:\n\n" << segmentation_markdown(run_scenes(o)) << "\n";
  }
  return md.str();
}

std::string scenes_markdown(const std::vector<SceneResult>& scenes) {
  std::ostringstream s;
  s << segmentation_markdown(scenes) << "\n";
  s << "| file | subset | plane precision | plane recall | labelled objects | touching | segmented "
       "(IoU >= 0.5) | classified as expected | detected clusters | matched 1:1 | over | under |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int eligible = 0, segmented = 0, checked = 0, correct = 0;
  for (const SceneResult& r : scenes) {
    int n = 0, touching = 0, seg = 0, cls = 0, chk = 0;
    for (const SceneObjectResult& o : r.objects) {
      ++n;
      if (o.touching) {
        ++touching;
        continue;
      }
      seg += o.segmented ? 1 : 0;
      if (o.segmented && !r.expect.empty()) {
        ++chk;
        cls += o.detected == r.expect ? 1 : 0;
      }
    }
    eligible += n - touching;
    segmented += seg;
    checked += chk;
    correct += cls;
    const std::string group = mosd_group(r.file);
    s << "| " << std::filesystem::path(r.file).filename().string() << " | "
      << (group.empty() ? (r.expect.empty() ? "-" : r.expect) : group) << " | "
      << f(r.plane_precision, 3) << " | " << f(r.plane_recall, 3) << " | " << n << " | " << touching
      << " | " << seg << "/" << (n - touching) << " | "
      << (r.expect.empty() ? std::string("-") : std::to_string(cls) + "/" + std::to_string(chk))
      << " | " << r.detected_objects << " | " << r.matched << "/" << n << " | " << r.over_segmented
      << " | " << r.under_segmented << " |\n";
  }
  s << "\nNon-touching labelled objects segmented: **" << segmented << "/" << eligible << " ("
    << f(eligible ? 100.0 * segmented / eligible : NAN)
    << " %)**; of those in the box and cylindric subsets, "
    << "classified as expected: **" << correct << "/" << checked << " ("
    << f(checked ? 100.0 * correct / checked : NAN) << " %)**.\n";
  return s.str();
}

std::string views_csv(const CatalogueRun& run) {
  std::ostringstream s;
  s << "object,category,expected,pose,yaw_deg,run,seed,detected,delta,truth_points,matched_points,"
       "detect_ms,"
       "grasp_label,d_roll_deg,d_pitch_deg,d_yaw_deg,d_t_cm\n";
  for (const ViewResult& v : run.views) {
    const std::string head = v.object + "," + v.category + "," + v.expected + "," + v.pose + "," +
                             f(v.yaw_deg, 0) + "," + std::to_string(v.run) + "," +
                             std::to_string(v.seed) + "," + v.detected + "," + f(v.delta, 4) + "," +
                             std::to_string(v.truth_points) + "," +
                             std::to_string(v.matched_points) + "," + f(v.detect_ms, 1);
    if (v.grasps.empty()) s << head << ",,,,,\n";
    for (const GraspError& g : v.grasps) {
      s << head << "," << g.label << "," << f(g.d_roll_deg, 3) << "," << f(g.d_pitch_deg, 3) << ","
        << f(g.d_yaw_deg, 3) << "," << f(g.d_t_cm, 3) << "\n";
    }
  }
  return s.str();
}

nlohmann::json catalogue_json(const CatalogueRun& run, int runs) {
  nlohmann::json j;
  const auto rows = class_table(run.views);
  const Accuracy a = overall_accuracy(rows);
  j["runs"] = runs;
  j["entries"] = run.entries;
  j["skipped"] = run.skipped;
  j["wall_s"] = run.wall_s;
  j["accuracy"] = {{"counted", a.counted},
                   {"correct", a.correct},
                   {"percent", a.percent},
                   {"worst_object", a.worst_object},
                   {"worst_percent", a.worst_percent}};
  j["confusion"] = {{"rows_expected", expected_classes()},
                    {"columns_detected", detected_classes()},
                    {"counts", confusion(run.views)}};
  j["per_object"] = nlohmann::json::array();
  for (const ClassRow& r : rows) {
    j["per_object"].push_back(
        {{"object", r.object},
         {"category", r.category},
         {"expected", r.expected},
         {"poses", r.poses},
         {"cylinder", r.cylinder},
         {"sphere", r.sphere},
         {"box", r.box},
         {"none", r.none},
         {"percent_correct", std::isfinite(r.percent_correct) ? nlohmann::json(r.percent_correct)
                                                              : nlohmann::json()}});
  }
  auto stat = [](const Stat& s) {
    return nlohmann::json{
        {"n", s.n},
        {"mean", std::isfinite(s.mean) ? nlohmann::json(s.mean) : nlohmann::json()},
        {"stderr", std::isfinite(s.stderr_) ? nlohmann::json(s.stderr_) : nlohmann::json()}};
  };
  j["grasps"] = nlohmann::json::array();
  for (const GraspRow& r : grasp_table(run.views)) {
    j["grasps"].push_back({{"object", r.object},
                           {"grasps", r.grasps},
                           {"ideal_missing", r.missing},
                           {"detected_extra", r.extra},
                           {"abs_d_roll_deg", stat(r.d_roll)},
                           {"abs_d_pitch_deg", stat(r.d_pitch)},
                           {"abs_d_yaw_deg", stat(r.d_yaw)},
                           {"d_t_cm", stat(r.d_t)}});
  }
  j["views"] = nlohmann::json::array();
  for (const ViewResult& v : run.views) j["views"].push_back(to_json(v));
  return j;
}

std::string command_output(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return "unknown";
  char buf[256];
  while (fgets(buf, sizeof buf, p) != nullptr) out += buf;
  pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out.empty() ? "unknown" : out;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  int cores = 0;
  std::string model = "unknown";
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      ++cores;
      model = line.substr(line.find(':') + 2);
    }
  }
  return model + " (" + std::to_string(cores) + " logical CPUs)";
}

CatalogueRunOptions catalogue_options(const EvalArgs& a) {
  CatalogueRunOptions o;
  o.catalogue = a.catalogue.empty() ? default_catalogue_path() : a.catalogue;
  o.data_dir = a.data_dir.empty() ? default_data_dir() : a.data_dir;
  o.config = a.config;
  o.runs = a.runs;
  o.threads = a.threads;
  o.only = a.objects;
  return o;
}

std::vector<std::string> default_scene_files(const std::string& data_dir) {
  std::vector<std::string> files;
  const std::filesystem::path dir = std::filesystem::path(data_dir) / "scenes" / "mosd";
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".pcd") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end(), [](const std::string& a, const std::string& b) {
    const std::string na = std::filesystem::path(a).stem().string(),
                      nb = std::filesystem::path(b).stem().string();
    if (na.size() != nb.size()) return na.size() < nb.size();
    return na < nb;
  });
  return files;
}

}  // namespace

RepositoryState repository_state(const std::string& dir) {
  RepositoryState r;
  r.commit = command_output("git -C '" + dir + "' rev-parse HEAD 2>/dev/null");
  r.dirty = command_output("git -C '" + dir +
                           "' status --porcelain --untracked-files=no 2>/dev/null") != "unknown";
  return r;
}

int run_eval_catalogue(const EvalArgs& args, bool classify_table, bool grasp_table_out) {
  CatalogueRunOptions o = catalogue_options(args);
  o.grasps = grasp_table_out;
  const CatalogueRun run = run_catalogue(o);
  if (classify_table) std::cout << classify_markdown(run, o.runs) << "\n";
  if (grasp_table_out) std::cout << grasps_markdown(run) << "\n";
  std::cout << run.views.size() << " views of " << run.entries << " objects in " << f(run.wall_s)
            << " s\n";
  if (!args.output.empty()) {
    ensure_dir(args.output);
    const std::string stem = classify_table ? "classify" : "grasps";
    write_file_atomic(join(args.output, stem + ".json"),
                      catalogue_json(run, o.runs).dump(1) + "\n");
    write_file_atomic(join(args.output, stem + ".csv"), views_csv(run));
    if (classify_table)
      write_file_atomic(join(args.output, "confusion.svg"), confusion_svg(confusion(run.views)));
  }
  return 0;
}

int run_eval_scenes(const EvalArgs& args) {
  SceneRunOptions o;
  o.files = args.files;
  o.expect = args.expect;
  o.config = args.config;
  const std::vector<SceneResult> scenes = run_scenes(o);
  std::cout << scenes_markdown(scenes);
  if (!args.output.empty()) {
    ensure_dir(args.output);
    nlohmann::json j = nlohmann::json::array();
    for (const SceneResult& s : scenes) j.push_back(to_json(s));
    write_file_atomic(join(args.output, "scenes.json"), j.dump(1) + "\n");
    std::ostringstream csv;
    csv << "file,expect,object_id,points,touching,best_iou,segmented,detected\n";
    for (const SceneResult& s : scenes)
      for (const SceneObjectResult& ob : s.objects)
        csv << s.file << "," << s.expect << "," << ob.id << "," << ob.points << "," << ob.touching
            << "," << f(ob.best_iou, 4) << "," << ob.segmented << "," << ob.detected << "\n";
    write_file_atomic(join(args.output, "scenes.csv"), csv.str());
  }
  return 0;
}

int run_eval_report(const EvalArgs& args) {
  const std::string out = args.output.empty() ? std::string("docs") : args.output;
  const std::string data_dir = args.data_dir.empty() ? default_data_dir() : args.data_dir;
  const std::string assets = join(out, "results");
  // The commit and state of the repository the report goes into (docs/ of the source tree),
  // before this run writes its own outputs into it; "unknown" outside a repository.
  ensure_dir(out);
  const RepositoryState repo = repository_state(out);
  ensure_dir(assets);
  const auto start = std::chrono::steady_clock::now();
  CatalogueRunOptions o = catalogue_options(args);
  const CatalogueRun run = run_catalogue(o);
  SceneRunOptions so;
  so.files = args.files.empty() ? default_scene_files(data_dir) : args.files;
  so.config = args.config;
  const std::vector<SceneResult> scenes = run_scenes(so);
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  write_file_atomic(join(assets, "catalogue.json"), catalogue_json(run, o.runs).dump(1) + "\n");
  write_file_atomic(join(assets, "catalogue.csv"), views_csv(run));
  nlohmann::json sj = nlohmann::json::array();
  for (const SceneResult& s : scenes) sj.push_back(to_json(s));
  write_file_atomic(join(assets, "scenes.json"), sj.dump(1) + "\n");
  write_file_atomic(join(assets, "confusion.svg"), confusion_svg(confusion(run.views)));
  const std::vector<std::string> pictures = write_scene_pictures(scenes, assets);
  const std::string segmenter_pictures = write_segmenter_pictures(scenes, assets);
  const std::string segmenter_tables = segmenter_tables_markdown(so);

  utsname u{};
  uname(&u);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double cpu_s = usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
                       (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
  std::ostringstream md;
  md << "# Results\n\n"
     << "Generated by `"
     << (args.command_line.empty() ? "primgrasp eval report" : args.command_line)
     << "` (`make eval`); do not edit by hand. Definitions of every figure: docs/eval.md.\n\n"
     << "- commit: `" << repo.commit << "`" << (repo.dirty ? " (with uncommitted changes)" : "")
     << "\n- machine: " << u.machine << ", " << cpu_model() << "\n"
     << "- threads: " << o.threads << "; wall time of the whole run: " << f(total_s)
     << " s (catalogue " << f(run.wall_s) << " s, " << run.views.size()
     << " views); CPU time (user + system) " << f(cpu_s)
     << " s -- the machine is shared, so the wall time includes other processes' load\n"
     << "- config: " << (args.config.empty() ? std::string("the defaults") : args.config)
     << "; runs per object pose and yaw: " << o.runs << " (seed = 1 + run * yaws + yaw index)\n"
     << "- intent: see [results-intent.md](results-intent.md)\n"
     << "- grasps executed in the physics simulation (approach, close, lift, hold 60 s): see "
        "[results-execution.md](results-execution.md), written by `primgrasp eval execution` "
        "in the same `make eval`; its [Targets](results-execution.md#targets) table states the "
        "execution targets (single objects >= 95 % per gripper, multi-object scenes >= 90 % "
        "with the collision check, >= 15 points above the naive baseline, every failure with a "
        "cause) with the measured figures and by how much each is missed, and [why]"
        "(results-execution.md#where-the-targets-are-missed-and-why) gives the failure causes\n\n";
  const Accuracy a = overall_accuracy(class_table(run.views));
  const GraspRow all = grasp_table(run.views).back();
  int eligible = 0, segmented = 0, checked = 0, correct = 0;
  for (const SceneResult& s : scenes)
    for (const SceneObjectResult& ob : s.objects) {
      if (ob.touching) continue;
      ++eligible;
      segmented += ob.segmented;
      if (ob.segmented && !s.expect.empty()) {
        ++checked;
        correct += ob.detected == s.expect;
      }
    }
  auto met = [](bool ok) { return ok ? "met" : "**missed**"; };
  const double seg_pct = eligible ? 100.0 * segmented / eligible : NAN;
  const double cls_pct = checked ? 100.0 * correct / checked : NAN;
  md << "## Targets: classification, grasp pose error, segmentation\n\n"
     << "| target | measured | |\n|---|---|---|\n"
     << "| classification >= 99 % overall | " << f(a.percent, 2) << " % (" << a.correct << "/"
     << a.counted << ") | " << met(a.percent >= 99.0) << " |\n"
     << "| no object type below 90 % | worst " << a.worst_object << " " << f(a.worst_percent)
     << " % | " << met(a.worst_percent >= 90.0) << " |\n"
     << "| mean δT <= 1.0 cm | " << pm(all.d_t) << " cm | " << met(all.d_t.mean <= 1.0) << " |\n"
     << "| mean \\|δR\\|, \\|δP\\|, \\|δY\\| <= 3 deg | " << pm(all.d_roll) << ", "
     << pm(all.d_pitch) << ", " << pm(all.d_yaw) << " deg | "
     << met(all.d_roll.mean <= 3 && all.d_pitch.mean <= 3 && all.d_yaw.mean <= 3) << " |\n"
     << "| mOSD: >= 90 % of non-touching objects segmented | " << segmented << "/" << eligible
     << " = " << f(seg_pct) << " % | " << met(seg_pct >= 90) << " |\n"
     << "| mOSD: >= 95 % of those classified as expected | " << correct << "/" << checked << " = "
     << f(cls_pct) << " % | " << met(cls_pct >= 95) << " |\n\n";
  // Where the classification misses: per object below 90 %, the wrong classes and their Delta.
  md << "## Where the targets are missed, and why\n\n"
     << "Every threshold is the config default (Table I bands: sphere [0, 0.10], cylinder (0.10, "
        "0.40], "
        "box (0.40, 1]; selection.method and its fit_tolerance and fit_margin as in "
        "docs/config.md); "
        "nothing was tuned on these clouds. A view is misclassified when the selection stage picks "
        "another primitive: with `paper`, Delta (Eq. 5) falls in another band; with `compare` (the "
        "default), Delta's band is kept because no neighbouring primitive explains clearly more of "
        "the cluster, or a neighbour explains more (primitives.md); none = no fit succeeded. "
        "Objects "
        "below 90 %, with the Delta of their wrong views:\n\n"
     << "| object | wrong views | detected as | Delta of the wrong views (min - max) "
        "|\n|---|---|---|---|\n";
  int listed = 0;
  for (const ClassRow& r : class_table(run.views)) {
    if (r.expected == "other" || !(r.percent_correct < 90.0)) continue;
    ++listed;
    std::map<std::string, int> wrong;
    double lo = INFINITY, hi = -INFINITY;
    int n = 0;
    for (const ViewResult& v : run.views) {
      if (v.object != r.object || v.detected == v.expected) continue;
      ++n;
      ++wrong[v.detected];
      if (std::isfinite(v.delta)) {
        lo = std::min(lo, v.delta);
        hi = std::max(hi, v.delta);
      }
    }
    std::string as;
    for (const auto& [cls, k] : wrong)
      as += (as.empty() ? "" : ", ") + cls + " " + std::to_string(k);
    md << "| " << r.object << " | " << n << "/" << r.poses << " | " << as << " | "
       << (std::isfinite(lo) ? f(lo, 2) + " - " + f(hi, 2) : std::string("n/a")) << " |\n";
  }
  if (listed == 0) md << "| (none) | | | |\n";
  md << "\nmOSD objects not classified as expected (segmented, non-touching):\n\n"
     << "| file | object id | expected | detected | IoU |\n|---|---|---|---|---|\n";
  listed = 0;
  for (const SceneResult& sc : scenes)
    for (const SceneObjectResult& ob : sc.objects) {
      if (ob.touching || !ob.segmented || sc.expect.empty() || ob.detected == sc.expect) continue;
      ++listed;
      md << "| " << std::filesystem::path(sc.file).filename().string() << " | " << ob.id << " | "
         << sc.expect << " | " << ob.detected << " | " << f(ob.best_iou, 2) << " |\n";
    }
  if (listed == 0) md << "| (none) | | | | |\n";
  md << "\n";
  md << "## Classification on the catalogue (Table V)\n\n"
     << "Every object alone at look_at [0, 0] (0.75 m in front of the sensor's foot, optical "
        "centre 0.75 m "
        "above the table, Kinect 640x480, f = 525 px, Kinect axial noise), each allowed pose, yaw "
        "0, 45, -45, 90 deg, "
     << o.runs
     << " runs. Detected = the primitive of the detected cluster holding most of the object's "
        "pixels "
        "(none = no primitive fitted or no cluster).\n\n"
     << classify_markdown(run, o.runs) << "\n![confusion matrix](results/confusion.svg)\n\n";
  md << "## Grasp pose against the ideal grasp (Table VI)\n\n"
     << "Correctly classified views only; per semantic group (label) present in both the ideal and "
        "the detected "
        "grasps. Mean ± standard error of the mean over all matched grasps.\n\n"
     << grasps_markdown(run) << "\n";
  {
    std::set<std::string> excluded;
    for (const ViewResult& v : run.views)
      if (!v.ideal_grasps) excluded.insert(v.object);
    if (!excluded.empty()) {
      md << "Not measured (`ideal_grasps: false` in the catalogue: the ground truth's ideal "
            "primitive "
            "is not the object's shape, see the catalogue's comment):";
      for (const std::string& e : excluded) md << " " << e;
      md << ".\n\n";
    }
  }
  md << "## Labelled real scenes (mOSD)\n\n" << scenes_markdown(scenes) << "\n";
  for (const std::string& p : pictures) {
    md << "![" << p << ".svg](results/" << p << ".svg)\n\n[" << p << ".html](results/" << p
       << ".html): the same detection in 3-D (`primgrasp view`, " << kPagePoints
       << " points at most)\n\n";
  }
  md << "### Touching objects: each segmenter\n\n"
        "The same "
     << so.files.size()
     << " files segmented by each in-tree segmenter (the "
        "config with only `segmenter` changed; docs/segmentation.md):\n\n"
     << segmenter_tables;
  if (!segmenter_pictures.empty()) {
    md << "The hard scenes clustered by `euclidean` (before) and by `lccp` (after), each "
          "cluster in its own colour:\n\n"
       << segmenter_pictures << "\n";
  }
  md << "Machine-readable: [catalogue.json](results/catalogue.json), "
        "[catalogue.csv](results/catalogue.csv), "
        "[scenes.json](results/scenes.json).\n";
  write_file_atomic(join(out, "results.md"), md.str());
  std::cout << "wrote " << join(out, "results.md") << " in " << f(total_s) << " s\n";
  return 0;
}

}  // namespace primgrasp::eval
