#include "report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "primgrasp/io.h"
#include "scenes.h"

namespace bench {
namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string ms(const RunRecord* r) {
  return r ? fmt(r->cpu_ms < 10 ? "%.2f" : "%.1f", r->cpu_ms) : "–";
}

double counter(const RunRecord* r, const std::string& key, double fallback = NAN) {
  if (!r) return fallback;
  auto it = r->counters.find(key);
  return it == r->counters.end() ? fallback : it->second;
}

std::string ratio(const RunRecord* num, const RunRecord* den) {
  if (!num || !den || den->cpu_ms <= 0) return "–";
  const double x = num->cpu_ms / den->cpu_ms;
  return fmt(x < 10 ? "%.2fx" : "%.0fx", x);
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return buf;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  in >> a >> b >> c;
  return fmt("%.1f, ", a) + fmt("%.1f, ", b) + fmt("%.1f", c);
}

std::string wall(const RunRecord* r) {
  return r ? fmt(r->real_ms < 10 ? "%.2f" : "%.1f", r->real_ms) : "–";
}

// Scenes the speed targets are about: the mug and the mOSD scenes.
std::vector<const SceneSpec*> real_scenes(const std::vector<RunRecord>& records) {
  std::vector<const SceneSpec*> out;
  for (const SceneSpec& s : all_scenes())
    if (s.kind == SceneKind::kReal && median_of(records, "e2e/primgrasp/" + s.name))
      out.push_back(&s);
  return out;
}

// ---- the SVG plot: end-to-end median time against finite points, log-log ----------------------
struct Series {
  std::string label, colour;
  std::vector<std::pair<double, double>> points;  // (finite points, ms)
};

std::string svg_plot(const std::vector<Series>& series) {
  double xmin = 1e300, xmax = 0, ymin = 1e300, ymax = 0;
  for (const Series& s : series)
    for (auto [x, y] : s.points) {
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
  if (xmax <= 0 || ymax <= 0) return "";
  const double lx0 = std::floor(std::log10(xmin)), lx1 = std::ceil(std::log10(xmax));
  const double ly0 = std::floor(std::log10(ymin)),
               ly1 = std::max(ly0 + 1, std::ceil(std::log10(ymax)));
  const double W = 760, H = 460, L = 70, R = 200, T = 30, B = 50;
  auto X = [&](double x) { return L + (std::log10(x) - lx0) / (lx1 - lx0) * (W - L - R); };
  auto Y = [&](double y) { return H - B - (std::log10(y) - ly0) / (ly1 - ly0) * (H - T - B); };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << L
    << "\" y=\"18\" font-size=\"14\">End-to-end median CPU time per frame "
       "against finite points (log-log)</text>\n";
  for (double d = lx0; d <= lx1 + 1e-9; d += 1) {
    const double x = X(std::pow(10, d));
    o << "<line x1=\"" << x << "\" y1=\"" << T << "\" x2=\"" << x << "\" y2=\"" << H - B
      << "\" stroke=\"#ddd\"/>\n<text x=\"" << x << "\" y=\"" << H - B + 16
      << "\" text-anchor=\"middle\">1e" << d << "</text>\n";
  }
  for (double d = ly0; d <= ly1 + 1e-9; d += 1) {
    const double y = Y(std::pow(10, d));
    o << "<line x1=\"" << L << "\" y1=\"" << y << "\" x2=\"" << W - R << "\" y2=\"" << y
      << "\" stroke=\"#ddd\"/>\n<text x=\"" << L - 6 << "\" y=\"" << y + 4
      << "\" text-anchor=\"end\">" << fmt("%g", std::pow(10, d)) << " ms</text>\n";
  }
  o << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\""
    << H - T - B << "\" fill=\"none\" stroke=\"black\"/>\n"
    << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 12
    << "\" text-anchor=\"middle\">finite points in the frame</text>\n";
  // Slope-1 guide through the first primgrasp point: what linear growth looks like.
  if (!series.empty() && !series[0].points.empty()) {
    auto pts = series[0].points;
    std::sort(pts.begin(), pts.end());
    const auto [x0, y0] = pts.front();
    const double x1 = std::pow(10, lx1);
    const double y1 = y0 * x1 / x0;
    o << "<line x1=\"" << X(x0) << "\" y1=\"" << Y(y0) << "\" x2=\"" << X(x1) << "\" y2=\"" << Y(y1)
      << "\" stroke=\"#888\" stroke-dasharray=\"5,4\"/>\n";
  }
  double ly = T + 10;
  for (const Series& s : series) {
    for (auto [x, y] : s.points)
      o << "<circle cx=\"" << X(x) << "\" cy=\"" << Y(y) << "\" r=\"4\" fill=\"" << s.colour
        << "\" fill-opacity=\"0.8\"/>\n";
    o << "<circle cx=\"" << W - R + 16 << "\" cy=\"" << ly << "\" r=\"4\" fill=\"" << s.colour
      << "\"/>\n<text x=\"" << W - R + 26 << "\" y=\"" << ly + 4 << "\">" << s.label << "</text>\n";
    ly += 20;
  }
  o << "<line x1=\"" << W - R + 8 << "\" y1=\"" << ly << "\" x2=\"" << W - R + 24 << "\" y2=\""
    << ly << "\" stroke=\"#888\" stroke-dasharray=\"5,4\"/>\n<text x=\"" << W - R + 26 << "\" y=\""
    << ly + 4 << "\">linear growth</text>\n</svg>\n";
  return o.str();
}

// Lines of callgrind_annotate's output: the totals and the first `top` function rows.
std::string profile_excerpt(const std::string& path, int top) {
  std::ifstream in(path);
  if (!in) return "";
  std::ostringstream o;
  std::string line;
  bool table = false;
  int rows = 0;
  while (std::getline(in, line) && rows < top) {
    if (line.find("PROGRAM TOTALS") != std::string::npos) o << line << "\n\n";
    if (line.find("file:function") != std::string::npos) {
      table = true;
      o << line << "\n";
      continue;
    }
    if (table && line.find_first_not_of("- ") != std::string::npos) {
      // C++ signatures run to hundreds of characters; the start names the function.
      o << (line.size() > 170 ? line.substr(0, 167) + "..." : line) << "\n";
      ++rows;
    }
  }
  return o.str();
}

}  // namespace

void CollectingReporter::ReportRuns(const std::vector<Run>& runs) {
  for (const Run& run : runs) {
    RunRecord r;
    r.name = run.run_name.function_name;
    r.aggregate = run.aggregate_name;
    r.real_ms = run.GetAdjustedRealTime();
    r.cpu_ms = run.GetAdjustedCPUTime();
    r.iterations = static_cast<long long>(run.iterations);
    r.error = run.error_occurred;
    r.error_message = run.error_message;
    for (const auto& [key, c] : run.counters) r.counters[key] = c.value;
    records_.push_back(std::move(r));
  }
  ConsoleReporter::ReportRuns(runs);
}

const RunRecord* median_of(const std::vector<RunRecord>& records, const std::string& name) {
  const RunRecord* single = nullptr;
  int plain = 0;
  for (const RunRecord& r : records) {
    if (r.name != name || r.error) continue;
    if (r.aggregate == "median") return &r;
    if (r.aggregate.empty()) {
      single = &r;
      ++plain;
    }
  }
  return plain == 1 ? single : nullptr;
}

std::vector<RunRecord> read_results_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read benchmark results '" + path + "'");
  // Google Benchmark writes non-finite counters (e.g. the stddev of one run) as bare NaN / inf,
  // which is not JSON: read them as null.
  std::stringstream text;
  text << in.rdbuf();
  static const std::regex kNonFinite(R"(:\s*-?(nan|NaN|inf|Inf|infinity)\b)");
  const std::string cleaned = std::regex_replace(text.str(), kNonFinite, ": null");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(cleaned);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot read benchmark results '" + path + "': " + e.what());
  }
  static const std::set<std::string> kNotCounters = {"family_index", "per_family_instance_index",
                                                     "repetitions",  "repetition_index",
                                                     "threads",      "iterations",
                                                     "real_time",    "cpu_time"};
  std::vector<RunRecord> out;
  for (const nlohmann::json& b : j.value("benchmarks", nlohmann::json::array())) {
    RunRecord r;
    // Registered names have three parts (kind/variant/scene); the rest are Google Benchmark's.
    const std::string run_name = b.value("run_name", "");
    std::size_t cut = 0;
    for (int part = 0; part < 3 && cut != std::string::npos; ++part)
      cut = run_name.find('/', cut == 0 && part == 0 ? 0 : cut + 1);
    r.name = run_name.substr(0, cut);
    r.aggregate = b.value("run_type", "") == "aggregate" ? b.value("aggregate_name", "") : "";
    const std::string unit = b.value("time_unit", "ms");
    const double scale = unit == "ns" ? 1e-6 : unit == "us" ? 1e-3 : unit == "s" ? 1e3 : 1.0;
    r.real_ms = b.value("real_time", 0.0) * scale;
    r.cpu_ms = b.value("cpu_time", 0.0) * scale;
    r.iterations = b.value("iterations", 0LL);
    r.error = b.value("error_occurred", false);
    r.error_message = b.value("error_message", "");
    for (const auto& [key, v] : b.items())
      if (v.is_number() && !kNotCounters.count(key)) r.counters[key] = v.get<double>();
    out.push_back(std::move(r));
  }
  return out;
}

int print_summary(const std::vector<RunRecord>& records) {
  std::set<std::string> names;
  int errors = 0;
  for (const RunRecord& r : records) {
    names.insert(r.name);
    if (r.error) {
      ++errors;
      std::printf("error: %s: %s\n", r.name.c_str(), r.error_message.c_str());
    }
  }
  std::printf("\nside by side (median CPU time per frame, ms; ratio = reference / primgrasp)\n");
  std::printf("%-22s %9s %11s %11s %11s %9s %9s\n", "scene", "finite", "primgrasp", "ref_full",
              "ref_voxel", "full/pg", "voxel/pg");
  for (const SceneSpec& s : all_scenes()) {
    const RunRecord* pg = median_of(records, "e2e/primgrasp/" + s.name);
    const RunRecord* full = median_of(records, "e2e/reference_full/" + s.name);
    const RunRecord* vox = median_of(records, "e2e/reference_voxel/" + s.name);
    if (!pg && !full && !vox) continue;
    const RunRecord* any = pg ? pg : full ? full : vox;
    std::printf("%-22s %9.0f %11s %11s %11s %9s %9s\n", s.name.c_str(), counter(any, "finite"),
                ms(pg).c_str(), ms(full).c_str(), ms(vox).c_str(), ratio(full, pg).c_str(),
                ratio(vox, pg).c_str());
  }
  for (const char* scene : {"mug", "synth_5obj"}) {
    const RunRecord* a = median_of(records, std::string("steady/allocations/") + scene);
    if (!a) continue;
    std::printf(
        "steady state %s: %.0f heap allocations per frame (%.2f MB), %.0f operator new; "
        "a copy of the output needs %.0f\n",
        scene, counter(a, "heap_allocs_per_frame"), counter(a, "heap_MB_per_frame"),
        counter(a, "cxx_new_per_frame"), counter(a, "output_allocs"));
  }
  const RunRecord* t1 = median_of(records, "threads/1/synth_5obj");
  const RunRecord* t2 = median_of(records, "threads/2/synth_5obj");
  if (t1 && t2) {
    std::printf(
        "threads on synth_5obj (wall): 1 thread %.1f ms, 2 threads %.1f ms, speed-up %.2fx\n",
        t1->real_ms, t2->real_ms, t1->real_ms / t2->real_ms);
  } else {
    std::printf("threads: not measured (filtered out)\n");
  }
  std::printf("bench summary: %zu benchmarks, %d errors\n", names.size(), errors);
  return errors;
}

void write_report(const std::vector<RunRecord>& records, const ReportInputs& in) {
  namespace fs = std::filesystem;
  const fs::path out_path(in.output_path);
  const std::string svg_name = out_path.stem().string() + "-time-vs-points.svg";
  std::ostringstream md;
  md << "# Performance\n\n"
     << "Generated by `make bench` (tests/bench, `build/bin/primgrasp_bench --bench-report`); "
        "do not edit by hand, rerun it. The speed targets, measured on this machine in one run. "
        "How the harness works and what each benchmark measures: the last section.\n\n"
     << "- commit: `" << in.commit << "`\n"
     << "- date: " << utc_now() << "\n"
     << "- machine: " << cpu_model() << ", " << std::thread::hardware_concurrency()
     << " cores (shared with other jobs while measuring: figures carry that noise)\n"
     << "- run: `" << in.run_settings
     << "`; times are the median of the repetitions of the "
        "process CPU time per frame, single thread (the default config; OMP_NUM_THREADS=1). CPU "
        "time rather than wall time because the machine is shared: with "
        "a load average above its core count, wall time mostly measures the wait for a core "
        "(the wall-time medians are in the end-to-end table)\n"
     << "- load average (1, 5, 15 min) when the report was written: " << load_average() << "\n";
  int single = 0;
  for (const RunRecord& r : records)
    if (r.aggregate.empty() && r.name.rfind("e2e/primgrasp/", 0) == 0) {
      const RunRecord* m = median_of(records, r.name);
      if (m && m->aggregate.empty()) ++single;
    }
  if (single > 0)
    md << "- " << single
       << " primgrasp end-to-end figures come from one repetition (the mean "
          "over its iterations), not a median of repetitions: see the run line\n";
  md << "\n";

  // ---- targets -------------------------------------------------------------------------------
  const std::vector<const SceneSpec*> reals = real_scenes(records);
  double worst_pg = 0, min_full = 1e300, min_vox = 1e300;
  std::string worst_scene, min_full_scene, min_vox_scene;
  for (const SceneSpec* s : reals) {
    const RunRecord* pg = median_of(records, "e2e/primgrasp/" + s->name);
    const RunRecord* full = median_of(records, "e2e/reference_full/" + s->name);
    const RunRecord* vox = median_of(records, "e2e/reference_voxel/" + s->name);
    if (pg->cpu_ms > worst_pg) {
      worst_pg = pg->cpu_ms;
      worst_scene = s->name;
    }
    if (full && full->cpu_ms / pg->cpu_ms < min_full) {
      min_full = full->cpu_ms / pg->cpu_ms;
      min_full_scene = s->name;
    }
    if (vox && vox->cpu_ms / pg->cpu_ms < min_vox) {
      min_vox = vox->cpu_ms / pg->cpu_ms;
      min_vox_scene = s->name;
    }
  }
  const RunRecord* u50 = median_of(records, "e2e/primgrasp/unorg_50k");
  const RunRecord* u300 = median_of(records, "e2e/primgrasp/unorg_300k");
  const RunRecord* u1m = median_of(records, "e2e/primgrasp/unorg_1M");
  const RunRecord* hd = median_of(records, "e2e/primgrasp/synth_5obj_1280x720");
  const RunRecord* alloc = median_of(records, "steady/allocations/mug");
  const PeakMemory* mug_mem = nullptr;
  for (const PeakMemory& m : in.memory)
    if (m.scene == "mug" && m.variant == "primgrasp") mug_mem = &m;

  md << "## Speed, memory and allocation targets\n\n| target | measured | |\n|---|---|---|\n";
  if (!reals.empty()) {
    md << "| mug and mOSD scenes, cloud in memory → grasps ≤ 10 ms | slowest " << worst_scene
       << ": " << fmt("%.1f", worst_pg) << " ms (every scene in the table below) | "
       << (worst_pg <= 10 ? "met" : "**missed** by " + fmt("%.1fx", worst_pg / 10)) << " |\n";
    if (min_full < 1e300)
      md << "| ≥ 100x faster than the full-density reference | lowest ratio "
         << fmt("%.1fx", min_full) << " (" << min_full_scene << ") | "
         << (min_full >= 100 ? "met" : "**missed** by " + fmt("%.1fx", 100 / min_full)) << " |\n";
    if (min_vox < 1e300)
      md << "| ≥ 10x faster than the 5 mm voxelised reference | lowest ratio "
         << fmt("%.2fx", min_vox) << " (" << min_vox_scene << ") | "
         << (min_vox >= 10 ? "met" : "**missed** by " + fmt("%.1fx", 10 / min_vox)) << " |\n";
  } else {
    md << "| real scenes | ../shared/data absent: not measured | – |\n";
  }
  if (u50 && u1m) {
    const double x50 = counter(u50, "finite"), x1m = counter(u1m, "finite");
    const double slope = std::log(u1m->cpu_ms / u50->cpu_ms) / std::log(x1m / x50);
    // 10% on the exponent: over 50k -> 1M points that is a factor 20^0.1 = 1.35 in time, the
    // order of the run-to-run spread of a shared 2-core machine.
    md << "| time grows no faster than linearly with the points | unorganized 50k → 1M: " << ms(u50)
       << " → " << ms(u1m) << " ms, exponent " << fmt("%.2f", slope)
       << (u300 ? " (300k: " + ms(u300) + " ms)" : "") << " | "
       << (slope <= 1.1 ? "met" : "**missed**") << " (judged ≤ 1.1) |\n";
  }
  if (hd)
    md << "| 1280x720 frame ≤ 30 ms | " << ms(hd) << " ms (synth_5obj_1280x720) | "
       << (hd->cpu_ms <= 30 ? "met" : "**missed** by " + fmt("%.1fx", hd->cpu_ms / 30)) << " |\n";
  if (alloc) {
    const double per = counter(alloc, "heap_allocs_per_frame"),
                 floor = counter(alloc, "output_allocs");
    md << "| steady state: no allocation per frame beyond the output | mug: " << fmt("%.0f", per)
       << " heap allocations per frame (" << fmt("%.1f", counter(alloc, "heap_MB_per_frame"))
       << " MB); a copy of the output needs " << fmt("%.0f", floor) << " | "
       << (per <= floor ? "met"
                        : "**missed** by " + fmt("%.0f", per - floor) +
                              (per - floor == 1 ? " allocation" : " allocations"))
       << " |\n";
  }
  if (mug_mem) {
    const double peak = std::max(mug_mem->load_peak_kb, mug_mem->detect_peak_kb) / 1024.0;
    md << "| peak memory ≤ 150 MB on the mug scene | " << fmt("%.0f", peak)
       << " MB resident at peak (process: plugins, file load, one detection) | "
       << (peak <= 150 ? "met" : "**missed** by " + fmt("%.0f", peak - 150) + " MB") << " |\n";
  }
  const RunRecord* t1 = median_of(records, "threads/1/synth_5obj");
  const RunRecord* t2 = median_of(records, "threads/2/synth_5obj");
  if (t1 && t2) {
    const double x = t1->real_ms / t2->real_ms;
    md << "| 2 threads ≥ 1.6x on the 5-object frame | wall time 1 thread " << wall(t1)
       << " ms, 2 threads " << wall(t2) << " ms: " << fmt("%.2fx", x) << " | "
       << (x >= 1.6 ? "met" : "**missed**") << " |\n";
  } else {
    md << "| 2 threads ≥ 1.6x on the 5-object frame | not measured (filtered out) | – |\n";
  }
  md << "| evaluation accuracy unchanged | not measured by this harness (the evaluation suite's "
        "figures) | – |\n\n";

  md << process_section(in.process, median_of(records, "e2e/primgrasp/mug"));

  // ---- side by side --------------------------------------------------------------------------
  md << "## End to end, side by side\n\n"
     << "Median CPU time per frame, ms (wall time in brackets). primgrasp: `Detector::detect` on "
        "the cloud in memory. "
        "Reference: the stock-PCL pipeline from a `pcl::PointCloud<pcl::PointXYZ>` in memory, at "
        "full density and with a 5 mm VoxelGrid first. Ratio = reference / primgrasp. Objects: "
        "clusters found (primgrasp: objects in the Detection, fitted = with a primitive).\n\n"
     << "| scene | points | finite | primgrasp | objects (fitted) | reference full | reference "
        "voxel "
        "| full / primgrasp | voxel / primgrasp |\n|---|---|---|---|---|---|---|---|---|\n";
  std::vector<Series> series{{"primgrasp", "#1f77b4", {}},
                             {"reference full", "#d62728", {}},
                             {"reference 5 mm voxel", "#ff7f0e", {}}};
  for (const SceneSpec& s : all_scenes()) {
    const RunRecord* pg = median_of(records, "e2e/primgrasp/" + s.name);
    const RunRecord* full = median_of(records, "e2e/reference_full/" + s.name);
    const RunRecord* vox = median_of(records, "e2e/reference_voxel/" + s.name);
    if (!pg) continue;
    const double finite = counter(pg, "finite");
    md << "| " << s.name << " | " << fmt("%.0f", counter(pg, "points")) << " | "
       << fmt("%.0f", finite) << " | " << ms(pg) << " (" << wall(pg) << ") | "
       << fmt("%.0f", counter(pg, "objects")) << " (" << fmt("%.0f", counter(pg, "fitted"))
       << ") | " << ms(full) << " | " << ms(vox) << " | " << ratio(full, pg) << " | "
       << ratio(vox, pg) << " |\n";
    series[0].points.emplace_back(finite, pg->cpu_ms);
    if (full) series[1].points.emplace_back(finite, full->cpu_ms);
    if (vox) series[2].points.emplace_back(finite, vox->cpu_ms);
  }
  md << "\nScenes without a file under ../shared/data are left out.\n\n"
     << "![time against points](" << svg_name << ")\n\n"
     << "The plot: every scene above, x = finite points of the frame, y = median CPU time; the "
        "dashed "
        "line has slope 1 through primgrasp's smallest frame.\n\n";

  // ---- stages -------------------------------------------------------------------------------
  md << "## Per stage\n\n"
     << "primgrasp's stages, each its own benchmark on the output of the stages before it "
        "(median CPU ms per frame, all clusters of the frame). `fit_*` and `grasps_*` run on the "
        "clusters whose Δ selects that primitive (– when none does).\n\n";
  std::vector<std::string> stage_scenes;
  for (const char* n : {"mug", "synth_1obj", "synth_5obj"})
    if (median_of(records, std::string("stage/support_plane/") + n)) stage_scenes.push_back(n);
  std::vector<std::string> stages;
  for (const RunRecord& r : records) {
    if (r.name.rfind("stage/", 0) != 0) continue;
    const std::string stage = r.name.substr(6, r.name.find('/', 6) - 6);
    if (std::find(stages.begin(), stages.end(), stage) == stages.end()) stages.push_back(stage);
  }
  md << "| stage |";
  for (const auto& s : stage_scenes) md << " " << s << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < stage_scenes.size(); ++i) md << "---|";
  md << "\n";
  for (const std::string& stage : stages) {
    md << "| " << stage << " |";
    for (const auto& s : stage_scenes) {
      const RunRecord* r = median_of(records, "stage/" + stage + "/" + s);
      const bool none = r && (stage.rfind("fit_", 0) == 0) && counter(r, "clusters", 1) == 0;
      const bool no_grasps = r && (stage.rfind("grasps_", 0) == 0) && counter(r, "grasps", 1) == 0;
      md << " " << (none || no_grasps ? "–" : ms(r)) << " |";
    }
    md << "\n";
  }
  // The detector's own stage timings (Detection::timing_ms) inside the end-to-end runs.
  md << "\nThe same split as the detector itself reports it (`timing_ms` of the Detection, mean "
        "over the end-to-end iterations, wall ms from the detector's steady clock):\n\n| stage |";
  std::vector<std::string> e2e_scenes;
  for (const char* n : {"mug", "learn33", "synth_5obj", "synth_5obj_1280x720", "unorg_1M"})
    if (median_of(records, std::string("e2e/primgrasp/") + n)) e2e_scenes.push_back(n);
  for (const auto& s : e2e_scenes) md << " " << s << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < e2e_scenes.size(); ++i) md << "---|";
  md << "\n";
  std::vector<std::string> timing_keys;
  for (const auto& s : e2e_scenes)
    for (const auto& [k, v] : median_of(records, "e2e/primgrasp/" + s)->counters)
      if (k.rfind("ms_", 0) == 0 &&
          std::find(timing_keys.begin(), timing_keys.end(), k) == timing_keys.end())
        timing_keys.push_back(k);
  for (const std::string& k : timing_keys) {
    md << "| " << k.substr(3) << " |";
    for (const auto& s : e2e_scenes) {
      const double v = counter(median_of(records, "e2e/primgrasp/" + s), k);
      md << " " << (std::isnan(v) ? "–" : fmt(v < 10 ? "%.2f" : "%.1f", v)) << " |";
    }
    md << "\n";
  }
  // The reference's split.
  const RunRecord* ref_mug = median_of(records, "e2e/reference_full/mug");
  const RunRecord* ref_mug_vox = median_of(records, "e2e/reference_voxel/mug");
  if (ref_mug) {
    md << "\nThe reference pipeline's split on the mug scene (wall ms, median over its "
          "repetitions):\n\n| stage | full density | 5 mm voxel |\n|---|---|---|\n";
    for (const auto& [k, v] : ref_mug->counters) {
      if (k.rfind("ms_", 0) != 0) continue;
      md << "| " << k.substr(3) << " | " << fmt("%.1f", v) << " | "
         << fmt("%.1f", counter(ref_mug_vox, k)) << " |\n";
    }
    md << "| voxel_grid | – | " << fmt("%.1f", counter(ref_mug_vox, "ms_voxel_grid")) << " |\n";
  }

  // ---- memory -------------------------------------------------------------------------------
  md << "\n## Memory\n\n"
     << "Peak resident memory per frame, each row a fresh process (`primgrasp_bench "
        "--bench-peak-memory=SCENE,VARIANT`): it builds the detector, loads or renders the scene, "
        "resets the peak (`/proc/self/clear_refs`), runs one detection and reads VmHWM. MB.\n\n"
     << "| scene | variant | resident before the frame | peak while loading | peak during the "
        "frame |\n"
     << "|---|---|---|---|---|\n";
  for (const PeakMemory& m : in.memory) {
    md << "| " << m.scene << " | " << m.variant << " | " << fmt("%.0f", m.rss_before_kb / 1024.0)
       << " | " << fmt("%.0f", m.load_peak_kb / 1024.0) << " | "
       << fmt("%.0f", m.detect_peak_kb / 1024.0) << " |\n";
  }
  md << "\nAllocations in steady state (`steady/allocations/*`: the detector reused, one frame of "
        "warm-up, then counted per frame by the bench binary's replaced `operator new` and "
        "malloc family):\n\n| scene | heap allocations / frame | MB / frame | operator new / frame "
        "| a copy of the output |\n|---|---|---|---|---|\n";
  for (const char* scene : {"mug", "synth_5obj"}) {
    const RunRecord* a = median_of(records, std::string("steady/allocations/") + scene);
    if (!a) continue;
    md << "| " << scene << " | " << fmt("%.0f", counter(a, "heap_allocs_per_frame")) << " | "
       << fmt("%.2f", counter(a, "heap_MB_per_frame")) << " | "
       << fmt("%.0f", counter(a, "cxx_new_per_frame")) << " | "
       << fmt("%.0f", counter(a, "output_allocs")) << " |\n";
  }
  if (const RunRecord* t = median_of(records, "threads/2/synth_5obj")) {
    // The kept helper thread's buffers: which thread takes which item varies, so this varies too.
    md << "| synth_5obj, 2 threads (`threads/2/synth_5obj`, mean over its frames) | "
       << fmt("%.1f", counter(t, "heap_allocs_per_frame")) << " | – | – | as above |\n";
  }
  md << "\nWhere they come from: `PRIMGRASP_ALLOC_TRACE=FILE primgrasp_bench "
        "--bench-detect-once=SCENE` keeps the call stack of every allocation of one steady-state "
        "frame and `tests/bench/alloc_sites.py FILE` groups them by call site (file:line with a "
        "`-g` build). Which buffers live across frames: docs/architecture.md, \"Buffers across "
        "frames\".\n";

  // ---- profile ------------------------------------------------------------------------------
  const std::string profile = in.profile_path.empty() ? "" : profile_excerpt(in.profile_path, 10);
  md << "\n## Profile\n\n";
  if (profile.empty()) {
    md << "No profile in this run (`make bench` makes one with valgrind).\n";
  } else {
    md << "`valgrind --tool=callgrind --instr-atstart=no` of one end-to-end detection on the mug "
          "scene (after one warm-up detection; `primgrasp_bench --bench-detect-once=mug`), "
          "`callgrind_annotate`, top 10 by instructions (Ir, exclusive):\n\n```\n"
       << profile << "```\n";
  }

  md << "\n## How it is measured\n\n"
        "- Binary: `build/bin/primgrasp_bench` (tests/bench/), Google Benchmark. `make bench` "
        "runs the profile, then every benchmark with repetitions, then one fresh process per "
        "memory row, and writes this file and the SVG. `ctest -R bench_smoke` runs three "
        "benchmarks one iteration each so the harness cannot rot; it asserts nothing on time.\n"
        "- Scenes: `mug` = ../shared/data/scenes/pcl/table_scene_mug_stereo_textured.pcd, "
        "`learnN` = ../shared/data/scenes/mosd/learnN.pcd; `synth_1obj`, `synth_5obj`, "
        "`synth_10obj`: 640x480 frames of the virtual sensor (docs/synth.md, Kinect noise, seed 7) "
        "with 1, 5 and 10 household objects, generated in tests/bench/scenes.cpp; "
        "`synth_5obj_1280x720`: the 5-object scene at 1280x720 (same vertical field of view, "
        "fx = fy = 787.5); `unorg_50k/300k/1M`: unorganized clouds from the 5-object frame's "
        "finite points, shuffled -- subsampled, or repeated with 1 mm Gaussian jitter up to the "
        "count.\n"
        "- `e2e/primgrasp/SCENE`: one `Detector` (default config, plugins from the build tree), "
        "reused; timed from the cloud in memory to the Detection.\n"
        "- `e2e/reference_full|reference_voxel/SCENE`: tests/bench/reference_pipeline.cpp, stock "
        "PCL with primgrasp's parameters: removeNaNFromPointCloud, [VoxelGrid 5 mm], "
        "SACSegmentation plane (1 cm, 1000 iterations, optimised coefficients), the points 8 mm to "
        "0.6 m above it, EuclideanClusterExtraction (2 cm, 200 to 250000 points), per cluster "
        "RadiusOutlierRemoval (1 cm, 5 neighbours), MovingLeastSquares (2 cm, order 2, normals), "
        "NormalEstimation k = 30 (curvature = σ, Eq. 4; Δ of Eq. 5 over the points below the 75% "
        "quantile), then SACSegmentationFromNormals cylinder (5 mm, normal weight 0.1, 1000 "
        "iterations, radius 1–15 cm) and SACSegmentation sphere (5 mm, 1000 iterations, radius "
        "1–20 cm) on every cluster. No grasp generation (the reference stops at the fits). 1 "
        "iteration x 3 repetitions.\n"
        "- `stage/STAGE/SCENE`: the stage functions of core/src (internal headers) and the plugin "
        "interfaces on inputs prepared by the stages before them. `segment_scene` is the whole of "
        "Sec. III (validation included; validation has no entry point of its own, its time is "
        "the `validate` row of the detector's split). `json_output` is `detection_to_json(d, "
        "true).dump(2)`.\n"
        "- `threads/1|2/synth_5obj`: a detector of its own with `threads: 1` or `2`, one warm-up "
        "frame; wall time, since CPU time adds the threads up, and heap allocations per frame. The "
        "detector splits the frame into small items, each started as "
        "soon as what it needs is done -- per cluster outlier removal and MLS, then its surface "
        "variation; per object, once every MLS and its own surface variation are done, every "
        "compared fit on its own (the alternatives first); per object the decision, completion "
        "and grasps as soon as its fits are done -- with the same Detection for any thread count "
        "(docs/architecture.md, Threads). The second thread needs an idle core: with a load "
        "average above 1 the speed-up measures the other jobs as well.\n";

  primgrasp::write_file_atomic(out_path.string(), md.str());
  primgrasp::write_file_atomic((out_path.parent_path() / svg_name).string(), svg_plot(series));
  std::printf("wrote %s and %s\n", out_path.c_str(), (out_path.parent_path() / svg_name).c_str());
}

}  // namespace bench
