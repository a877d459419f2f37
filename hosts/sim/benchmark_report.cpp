// docs/results-execution.md and its pictures (docs/execution.md, "Benchmark").
#include <sys/resource.h>
#include <sys/utsname.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include "benchmark.h"
#include "primgrasp/error.h"
#include "primgrasp/io.h"

namespace primgrasp::sim {

// Points on a geom whose projection's hull is its silhouette (world frame).
std::vector<Eigen::Vector3d> geom_points(const GeomState& g) {
  std::vector<Eigen::Vector3d> local;
  const Eigen::Vector3d s = g.size;
  auto sphere = [&local](const Eigen::Vector3d& c, const Eigen::Vector3d& r) {
    for (int i = 0; i <= 8; ++i) {
      for (int j = 0; j < 16; ++j) {
        const double th = M_PI * i / 8, ph = 2 * M_PI * j / 16;
        local.push_back(c + Eigen::Vector3d(r.x() * std::sin(th) * std::cos(ph),
                                            r.y() * std::sin(th) * std::sin(ph),
                                            r.z() * std::cos(th)));
      }
    }
  };
  switch (g.type) {
    case Part::Type::kBox:
      for (int k = 0; k < 8; ++k) {
        local.emplace_back((k & 1 ? 1 : -1) * s.x(), (k & 2 ? 1 : -1) * s.y(),
                           (k & 4 ? 1 : -1) * s.z());
      }
      break;
    case Part::Type::kSphere:
      sphere(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(s.x()));
      break;
    case Part::Type::kEllipsoid:
      sphere(Eigen::Vector3d::Zero(), s);
      break;
    case Part::Type::kCapsule:
      sphere({0, 0, -s.y()}, Eigen::Vector3d::Constant(s.x()));
      sphere({0, 0, s.y()}, Eigen::Vector3d::Constant(s.x()));
      break;
    case Part::Type::kCylinder:
      for (int j = 0; j < 24; ++j) {
        const double ph = 2 * M_PI * j / 24;
        for (double z : {-s.y(), s.y()})
          local.emplace_back(s.x() * std::cos(ph), s.x() * std::sin(ph), z);
      }
      break;
    case Part::Type::kMesh:
      return g.vertices;
  }
  for (Eigen::Vector3d& p : local) p = g.rotation * p + g.position;
  return local;
}

nlohmann::json to_json(const Row& r) {
  nlohmann::json j = {{"set", r.set},           {"gripper", r.gripper}, {"object", r.object},
                      {"pose", r.pose},         {"yaw_deg", r.yaw_deg}, {"method", r.method},
                      {"executed", r.executed}, {"cause", r.cause},     {"view_fits", r.view_fits}};
  if (r.scene >= 0) j["scene"] = r.scene;
  if (!r.executed) return j;
  j.update({{"kind", r.kind},
            {"label", r.label},
            {"rank", r.rank},
            {"fits_gripper", r.fits_gripper},
            {"collision_free", r.collision_free},
            {"success", r.result.success},
            {"lift_height", r.result.lift_height},
            {"object_width", r.result.object_width},
            {"cpu_s", r.result.cpu_s}});
  if (!r.primitive.empty()) j["primitive"] = r.primitive;
  if (!r.result.hit.empty()) j["hit"] = r.result.hit;
  return j;
}

namespace {

const std::vector<std::string> kCauses{
    "approach_collision",  "wider_than_omega", "empty_at_closing", "slipped_during_lift",
    "dropped_during_hold", "simulation_error", "not_detected",     "no_grasp"};

std::string f(double v, int precision = 1) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

struct Rate {
  int n = 0, ok = 0;
  std::map<std::string, int> causes;
  void add(const Row& r) {
    ++n;
    if (r.executed && r.result.success) {
      ++ok;
    } else {
      ++causes[r.cause];
    }
  }
  double pct() const { return n > 0 ? 100.0 * ok / n : NAN; }
  std::string text() const {
    return n > 0 ? f(pct()) + " % (" + std::to_string(ok) + "/" + std::to_string(n) + ")" : "-";
  }
  std::string cause_text() const {
    std::string out;
    for (const std::string& c : kCauses) {
      const auto it = causes.find(c);
      if (it == causes.end()) continue;
      out += (out.empty() ? "" : ", ") + c + " " + std::to_string(it->second);
    }
    return out.empty() ? "-" : out;
  }
};

template <typename Pred>
Rate rate(const std::vector<Row>& rows, Pred pred) {
  Rate r;
  for (const Row& row : rows) {
    if (pred(row)) r.add(row);
  }
  return r;
}

bool single_grasp(const Row& r, const std::string& gripper, const std::string& method) {
  return r.set == "single" && r.view_fits && r.executed && r.gripper == gripper &&
         r.method == method;
}
bool single_first(const Row& r, const std::string& gripper) {
  return r.set == "single" && r.view_fits && r.gripper == gripper && r.method == "detected" &&
         (!r.executed || r.rank == 0);
}

std::vector<std::string> ordered_unique(const std::vector<Row>& rows, const std::string& set,
                                        std::string Row::*field) {
  std::vector<std::string> out;
  for (const Row& r : rows) {
    if (r.set == set && std::find(out.begin(), out.end(), r.*field) == out.end())
      out.push_back(r.*field);
  }
  return out;
}

std::string single_summary(const BenchmarkRun& run, const std::vector<std::string>& grippers) {
  std::ostringstream s;
  s << "| gripper | detected grasps, all | detected, marked free by the check | first grasp per "
       "view | ideal grasps | naive baseline | failure causes of the detected grasps |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const std::string& g : grippers) {
    const Rate all = rate(run.rows, [&](const Row& r) { return single_grasp(r, g, "detected"); });
    s << "| " << g << " | **" << all.text() << "** | "
      << rate(run.rows,
              [&](const Row& r) { return single_grasp(r, g, "detected") && r.collision_free; })
             .text()
      << " | " << rate(run.rows, [&](const Row& r) { return single_first(r, g); }).text() << " | "
      << rate(run.rows, [&](const Row& r) { return single_grasp(r, g, "ideal"); }).text() << " | "
      << rate(run.rows, [&](const Row& r) { return single_grasp(r, g, "naive"); }).text() << " | "
      << all.cause_text() << " |\n";
  }
  return s.str();
}

// Success of the detected grasps per value of `field` (object, primitive, kind), per gripper.
std::string single_by(const BenchmarkRun& run, const std::vector<std::string>& grippers,
                      std::string Row::*field, const std::string& title, bool with_ideal) {
  std::ostringstream s;
  s << "| " << title;
  for (const std::string& g : grippers) s << " | " << g;
  if (with_ideal) s << " | ideal, mico";
  s << " |\n|---";
  for (std::size_t i = 0; i < grippers.size() + (with_ideal ? 1 : 0); ++i) s << "|---";
  s << "|\n";
  for (const std::string& v : ordered_unique(run.rows, "single", field)) {
    s << "| " << v;
    for (const std::string& g : grippers) {
      s << " | " << rate(run.rows, [&](const Row& r) {
                      return single_grasp(r, g, "detected") && r.*field == v;
                    }).text();
    }
    if (with_ideal) {
      s << " | " << rate(run.rows, [&](const Row& r) {
                      return single_grasp(r, "mico", "ideal") && r.*field == v;
                    }).text();
    }
    s << " |\n";
  }
  return s.str();
}

std::string multi_table(const BenchmarkRun& run, const std::string& set,
                        const std::vector<std::string>& methods) {
  std::ostringstream s;
  s << "| method | success over every object | failure causes |\n|---|---|---|\n";
  for (const std::string& m : methods) {
    const Rate r = rate(run.rows, [&](const Row& x) { return x.set == set && x.method == m; });
    if (r.n == 0) continue;
    s << "| " << m << " | **" << r.text() << "** | " << r.cause_text() << " |\n";
  }
  return s.str();
}

std::string join(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

std::string frame_svg(const Picture& p, const Snapshot& snap, const std::string& title) {
  static const char* palette[] = {"#4363d8", "#3cb44b", "#911eb4", "#46f0f0", "#f032e6", "#9a6324"};
  std::vector<eval::SvgSolid> solids;
  for (const GeomState& g : snap.geoms) {
    eval::SvgSolid solid;
    solid.points = geom_points(g);
    solid.background = g.object == -1;
    solid.colour = g.object == -1         ? "#dddddd"
                   : g.object == -2       ? "#2c3e50"
                   : g.object == p.target ? "#f58231"
                                          : palette[g.object % 6];
    solids.push_back(std::move(solid));
  }
  // A camera beside the sensor's view, 60 deg to its right and 25 deg up, looking at the focus
  // from `distance` (the synth convention: z forward, x = z x up, y = z x x).
  const double az = 60 * M_PI / 180, el = 25 * M_PI / 180, distance = 0.45 * 3 / p.zoom;
  const Eigen::Vector3d eye =
      p.focus + distance * Eigen::Vector3d(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el),
                                           std::sin(el));
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  const Eigen::Vector3d z = (p.focus - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  T.block<3, 1>(0, 0) = x;
  T.block<3, 1>(0, 1) = z.cross(x);
  T.block<3, 1>(0, 2) = z;
  T.block<3, 1>(0, 3) = eye;
  const int w = 400, h = 300;
  return eval::solids_svg(solids, T, title, 525, 525, w / 2.0, h / 2.0, w, h);
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

std::string targets_markdown(const BenchmarkRun& run, const std::vector<std::string>& grippers) {
  std::ostringstream s;
  s << "| target | measured | |\n|---|---|---|\n";
  for (const std::string& g : grippers) {
    const Rate r = rate(run.rows, [&](const Row& x) { return single_grasp(x, g, "detected"); });
    if (r.n == 0) continue;
    s << "| single objects >= 95 % of the detected grasps (paper, real MICO: 82 %), " << g << " | "
      << r.text() << " | "
      << (r.pct() >= 95 ? "met" : "**missed by " + f(95 - r.pct()) + " points**") << " |\n";
  }
  const Rate with =
      rate(run.rows, [](const Row& x) { return x.set == "multi" && x.method == "with_check"; });
  const Rate naive =
      rate(run.rows, [](const Row& x) { return x.set == "multi" && x.method == "naive"; });
  if (with.n > 0) {
    s << "| multi-object scenes >= 90 % with the collision check (first grasp of every object) | "
      << with.text() << " | "
      << (with.pct() >= 90 ? "met" : "**missed by " + f(90 - with.pct()) + " points**") << " |\n";
    const double d = with.pct() - naive.pct();
    s << "| >= 15 points above the naive baseline on the multi-object scenes | " << f(d)
      << " points (naive " << naive.text() << ") | "
      << (d >= 15 ? "met" : "**missed by " + f(15 - d) + " points**") << " |\n";
  }
  int without_cause = 0, failures = 0;
  for (const Row& r : run.rows) {
    if (r.executed && r.result.success) continue;
    ++failures;
    without_cause += r.cause.empty() || r.cause == "none" ? 1 : 0;
  }
  s << "| every failure has a cause | " << failures - without_cause << " of " << failures
    << " failures | " << (without_cause == 0 ? "met" : "**missed**") << " |\n";
  return s.str();
}

// Where the grasps fail, from the rows: per gripper the approach collisions by what they hit;
// in the scenes, whether the executed first grasp was one the check had marked colliding.
std::string why_markdown(const BenchmarkRun& run, const std::vector<std::string>& grippers) {
  std::ostringstream s;
  s << "## Where the targets are missed, and why\n\n"
    << "Single objects, detected grasps that failed, by cause and (approach collisions) by what "
       "the hand hit first:\n\n| gripper | failed | table | the target itself | another "
       "object | wider than Omega | nothing between the fingers | slipped or dropped |\n"
       "|---|---|---|---|---|---|---|---|\n";
  for (const std::string& g : grippers) {
    int failed = 0, table = 0, target = 0, other = 0, wide = 0, empty = 0, slip = 0;
    for (const Row& r : run.rows) {
      if (!single_grasp(r, g, "detected") || r.result.success) continue;
      ++failed;
      const std::string& hit = r.result.hit;
      table += r.cause == "approach_collision" && hit == "table";
      target += r.cause == "approach_collision" && hit == "target";
      other += r.cause == "approach_collision" && hit.rfind("object", 0) == 0;
      wide += r.cause == "wider_than_omega";
      empty += r.cause == "empty_at_closing";
      slip += r.cause == "slipped_during_lift" || r.cause == "dropped_during_hold";
    }
    s << "| " << g << " | " << failed << " | " << table << " | " << target << " | " << other
      << " | " << wide << " | " << empty << " | " << slip << " |\n";
  }
  int marked = 0, unmarked = 0, table = 0, neighbour = 0, none = 0, total = 0;
  for (const Row& r : run.rows) {
    if (r.set != "multi" || r.method != "with_check") continue;
    ++total;
    if (r.executed && r.result.success) continue;
    if (!r.executed) {
      ++none;
      continue;
    }
    (r.collision_free ? unmarked : marked)++;
    table += r.result.hit == "table";
    neighbour += r.result.hit.rfind("object", 0) == 0;
  }
  s << "\nMulti-object scenes with the check: of " << total << " objects, " << marked
    << " failed with a grasp the check had marked colliding -- none of the object's grasps was "
       "free, so the least bad was taken -- and "
    << unmarked
    << " with a grasp it had marked free (occluded parts of neighbours are "
       "unknown to it, and its hand is the adapter's boxes, the simulation's too, "
       "but the object moves when touched); "
    << none << " got no grasp. Approach collisions with the table: " << table
    << ", with a neighbour: " << neighbour << ".\n\n";
  return s.str();
}

std::string execution_markdown(const BenchmarkRun& run, const BenchmarkArgs& a) {
  // The commit and state of the repository the report goes into (docs/ of the source tree);
  // "unknown" outside a repository.
  const eval::RepositoryState repo = eval::repository_state(a.output);
  utsname u{};
  uname(&u);
  std::vector<double> cpu;
  for (const Row& r : run.rows) {
    if (r.executed && std::isfinite(r.result.cpu_s)) cpu.push_back(r.result.cpu_s);
  }
  std::sort(cpu.begin(), cpu.end());
  double sum = 0;
  for (double c : cpu) sum += c;
  std::ostringstream s;
  s << "# Grasp execution in a physics simulation\n\n"
    << "Generated by `" << a.command_line
    << "` (`make eval`); do not edit by hand. What is "
       "simulated, how, and the definition of every figure: [execution.md](execution.md).\n\n"
    << "- commit: `" << repo.commit << "`" << (repo.dirty ? " (with uncommitted changes)" : "")
    << "\n"
    << "- machine: " << u.machine << "; threads: " << a.threads << "; wall time " << f(run.wall_s)
    << " s (single objects " << f(run.single_s) << " s, scenes " << f(run.multi_s)
    << " s); CPU time (user + system) " << f(cpu_seconds()) << " s\n"
    << "- " << cpu.size()
    << " grasps executed, about 64 s of simulated time each when it holds; CPU "
    << "per grasp: mean " << f(cpu.empty() ? NAN : sum / cpu.size(), 3) << " s, median "
    << f(cpu.empty() ? NAN : cpu[cpu.size() / 2], 3) << " s, max "
    << f(cpu.empty() ? NAN : cpu.back(), 3) << " s\n\n";
  s << "## Targets\n\n" << targets_markdown(run, a.grippers) << "\n";
  std::ostringstream yaws;
  for (std::size_t y = 0; y < a.yaws.size(); ++y) yaws << (y ? ", " : "") << a.yaws[y];
  s << "## Single objects\n\nEvery catalogue object alone, every pose, yaw " << yaws.str()
    << " deg (one noisy view each); the views whose ideal grasps fit the gripper. Every detected "
       "grasp of the object is executed, in the detector's grasp order; \"first grasp\" counts "
       "each view once (a view without a grasp fails); \"marked free\" counts only the detected "
       "grasps whose hand the detector's collision check found free (what a robot that skips "
       "the marked ones executes). Ideal: the grasps of the true shape "
       "(docs/eval.md); naive: a top grasp at the cluster's centroid.\n\n"
    << single_summary(run, a.grippers) << "\n"
    << "![success per object](results/execution_success.svg)\n\n"
    << "### Per object (detected grasps)\n\n"
    << single_by(run, a.grippers, &Row::object, "object", true) << "\n"
    << "### Per detected primitive\n\n"
    << single_by(run, a.grippers, &Row::primitive, "primitive", false) << "\n### Per grasp kind\n\n"
    << single_by(run, a.grippers, &Row::kind, "kind", false) << "\n";
  std::set<std::string> excluded;
  for (const Row& r : run.rows) {
    if (r.set == "single" && !r.view_fits)
      excluded.insert(r.object + " " + r.pose + " (" + r.gripper + ")");
  }
  if (!excluded.empty()) {
    s << "Not counted (no ideal grasp fits the gripper): ";
    bool first = true;
    for (const std::string& e : excluded) s << (first ? "" : ", ") << e, first = false;
    s << ".\n\n";
  }
  s << "## Multi-object scenes\n\nSeeded scenes of 3-6 catalogue objects whose bounding circles "
       "are 1-5 cm apart, MICO; every object's first grasp (collision check: the detector's "
       "grasp order; without: fits the gripper, then the strategy's order).\n\n"
    << "### Evaluation scenes (seeds 1-" << a.scenes << ")\n\n"
    << multi_table(run, "multi", {"with_check", "without_check", "naive", "ideal"}) << "\n";
  std::vector<std::string> dev{"with_check"};
  for (double m : run.dev_margins) dev.push_back("margin_" + std::to_string(std::lround(1000 * m)));
  dev.insert(dev.end(), {"without_check", "naive", "ideal"});
  s << "### Development scenes (seeds 1001-" << 1000 + a.dev_scenes << ")\n\n"
    << "`collision.margin` (default " << f(1000 * run.chosen_margin, 0)
    << " mm = with_check) was chosen on these scenes; margin_N is the same detector with a "
       "margin of N mm.\n\n"
    << multi_table(run, "multi_dev", dev) << "\n";
  s << why_markdown(run, a.grippers);
  s << "## Pictures\n\nThe simulated state, drawn from 60 deg right of the sensor and 25 deg up: "
       "the target orange, "
       "the hand dark, other objects coloured.\n\n| at the grasp | at the end |\n|---|---|\n";
  for (const Picture& p : run.pictures) {
    const std::string stem = std::filesystem::path(p.file).stem().string();
    s << "| ![](results/" << stem << "_before.svg) | ![](results/" << stem << "_after.svg) |\n";
  }
  s << "\n## Objects\n\n| object | simulated as | mass |\n|---|---|---|\n";
  for (std::size_t i = 0; i < run.approximations.size(); ++i) {
    s << "| " << run.approximations[i].first << " | " << run.approximations[i].second << " | "
      << (i < run.masses.size() ? run.masses[i].second : "") << " |\n";
  }
  for (const std::string& k : run.skipped) s << "\nSkipped: " << k << "\n";
  return s.str();
}

}  // namespace

void write_execution_report(const BenchmarkRun& run, const BenchmarkArgs& a) {
  const std::string assets = join(a.output, "results");
  std::error_code ec;
  std::filesystem::create_directories(assets, ec);
  if (ec) throw InputError("cannot create '" + assets + "': " + ec.message());
  // The markdown first: it states whether the repository has uncommitted changes, which the
  // report's own files, once written, would be.
  std::ostringstream md;
  md << execution_markdown(run, a);
  nlohmann::json rows = nlohmann::json::array();
  for (const Row& r : run.rows) rows.push_back(to_json(r));
  write_file_atomic(join(assets, "execution.json"), rows.dump(1) + "\n");
  // Pictures.
  std::vector<std::string> labels = ordered_unique(run.rows, "single", &Row::object);
  std::vector<eval::BarSeries> series;
  const char* colours[] = {"#4363d8", "#3cb44b", "#f58231"};
  for (std::size_t g = 0; g < a.grippers.size(); ++g) {
    eval::BarSeries b{a.grippers[g], colours[g % 3], {}};
    for (const std::string& o : labels) {
      b.percent.push_back(rate(run.rows, [&](const Row& r) {
                            return single_grasp(r, a.grippers[g], "detected") && r.object == o;
                          }).pct());
    }
    series.push_back(b);
  }
  write_file_atomic(
      join(assets, "execution_success.svg"),
      eval::bar_chart_svg(labels, series,
                          "single objects: detected grasps held for 60 s, per object and gripper"));
  for (const Picture& p : run.pictures) {
    const std::string stem = std::filesystem::path(p.file).stem().string();
    write_file_atomic(join(assets, stem + "_before.svg"),
                      frame_svg(p, p.before, p.title + " -- at the grasp"));
    write_file_atomic(join(assets, stem + "_after.svg"),
                      frame_svg(p, p.after, p.title + " -- at the end"));
  }
  write_file_atomic(join(a.output, "results-execution.md"), md.str());
}

}  // namespace primgrasp::sim
