// primgrasp_bench: the benchmark harness (docs/performance.md).
//
//   primgrasp_bench [--benchmark_* flags] [--bench-smoke] [--bench-report=FILE.md
//                   --bench-profile=CALLGRIND.txt --bench-commit=SHA
//                   --bench-memory-scenes=mug,learn33 (default: every scene)
//                   --bench-merge=A.json,B.json (earlier --benchmark_out files of this binary)]
//   primgrasp_bench --bench-peak-memory=SCENE,VARIANT   (one fresh process per memory figure)
//   primgrasp_bench --bench-detect-once=SCENE           (what callgrind profiles)
//   primgrasp_bench --bench-first-frame=SCENE           (a fresh process's first frame)
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#endif

#include "alloc_counter.h"
#include "bench_common.h"
#include "primgrasp/error.h"
#include "process.h"
#include "reference_pipeline.h"
#include "report.h"
#include "scenes.h"

namespace bench {

namespace {
bool g_smoke = false;
}  // namespace

bool smoke_mode() {
  return g_smoke;
}
void set_smoke_mode(bool on) {
  g_smoke = on;
}

Env& env() {
  static Env* e = [] {
    auto* out = new Env;  // lives for the process: plugins stay loaded to the end
    out->config = primgrasp::default_config(out->registry);
    out->detector = std::make_unique<primgrasp::Detector>(out->config, out->registry);
    return out;
  }();
  return *e;
}

benchmark::internal::Benchmark* configure(benchmark::internal::Benchmark* b, bool slow) {
  b->Unit(benchmark::kMillisecond);
  if (smoke_mode()) return b->Iterations(1)->Repetitions(1);
  if (slow) b->Iterations(1)->Repetitions(3);
  return b;
}

namespace {

long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(key);
  while (std::getline(in, line))
    if (line.compare(0, n, key) == 0) return std::stol(line.substr(n + 1));
  return -1;
}

// Child mode: one scene, one variant, one frame; prints one line the parent parses.
int peak_memory_child(const std::string& arg) {
  const auto comma = arg.find(',');
  const std::string scene = arg.substr(0, comma);
  const std::string variant = comma == std::string::npos ? "primgrasp" : arg.substr(comma + 1);
  const SceneSpec* spec = child_scene(scene);
  if (spec == nullptr) return 3;
  Env& e = env();
  const auto cloud = load_scene(*spec);
  pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_cloud;
  ReferenceParams params;
  if (variant != "primgrasp") {
    pcl_cloud = to_pcl(*cloud);
    params = reference_params(e.config, variant == "reference_voxel" ? 0.005 : 0.0);
  }
  const long before = status_kb("VmRSS:");
  const long load_peak = status_kb("VmHWM:");
  { std::ofstream("/proc/self/clear_refs") << "5"; }  // reset VmHWM to the current RSS
  if (variant == "primgrasp") {
    primgrasp::Detection d = e.detector->detect(*cloud);
    benchmark::DoNotOptimize(d);
  } else if (variant == "reference_full" || variant == "reference_voxel") {
    ReferenceResult r = run_reference(pcl_cloud, params);
    benchmark::DoNotOptimize(r);
  } else {
    std::fprintf(stderr,
                 "primgrasp_bench: unknown variant '%s' (primgrasp, reference_full, "
                 "reference_voxel)\n",
                 variant.c_str());
    return 2;
  }
  std::printf("peak_memory %s %s %ld %ld %ld\n", scene.c_str(), variant.c_str(), before, load_peak,
              status_kb("VmHWM:"));
  return 0;
}

int detect_once(const std::string& scene) {
  const SceneSpec* spec = child_scene(scene);
  if (spec == nullptr) return 3;
  const auto cloud = load_scene(*spec);
  const primgrasp::Detector& detector = *env().detector;
  primgrasp::Detection warm = detector.detect(*cloud);  // first-call costs stay out
  set_alloc_counting(true);
  const AllocCounts c0 = alloc_counts();
  CALLGRIND_START_INSTRUMENTATION;
  primgrasp::Detection d = detector.detect(*cloud);
  CALLGRIND_STOP_INSTRUMENTATION;
  const AllocCounts c1 = alloc_counts();
  {
    primgrasp::Detection copy = d;
    benchmark::DoNotOptimize(copy);
  }  // what the output needs
  const AllocCounts c2 = alloc_counts();
  set_alloc_counting(false);
  std::printf(
      "detect-once %s: %zu objects, %.1f ms, %llu heap allocations (%.2f MB); a copy of "
      "the output needs %llu\n",
      scene.c_str(), d.objects.size(), d.total_ms,
      static_cast<unsigned long long>(c1.heap - c0.heap),
      static_cast<double>(c1.heap_bytes - c0.heap_bytes) / 1e6,
      static_cast<unsigned long long>(c2.heap - c1.heap));
  return 0;
}

std::string self_exe() {
  std::array<char, 4096> buf{};
  const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  return n > 0 ? std::string(buf.data(), static_cast<std::size_t>(n)) : "primgrasp_bench";
}

// `only`: comma-separated scene names, empty for every scene.
std::vector<PeakMemory> measure_memory(const std::string& only) {
  auto wanted = [&](const std::string& name) {
    return only.empty() || ("," + only + ",").find("," + name + ",") != std::string::npos;
  };
  std::vector<std::pair<std::string, std::string>> jobs;
  for (const SceneSpec& s : all_scenes()) {
    if (!scene_available(s) || !wanted(s.name)) continue;
    jobs.emplace_back(s.name, "primgrasp");
  }
  for (const char* s : {"mug", "learn33"}) {
    const SceneSpec* spec = find_scene(s);
    if (!spec || !scene_available(*spec) || !wanted(s)) continue;
    jobs.emplace_back(s, "reference_full");
    jobs.emplace_back(s, "reference_voxel");
  }
  std::vector<PeakMemory> out;
  const std::string exe = self_exe();
  for (const auto& [scene, variant] : jobs) {
    const std::string cmd = "'" + exe + "' --bench-peak-memory=" + scene + "," + variant;
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe) continue;
    char line[512];
    PeakMemory m;
    while (std::fgets(line, sizeof line, pipe)) {
      char s[128], v[64];
      if (std::sscanf(line, "peak_memory %127s %63s %ld %ld %ld", s, v, &m.rss_before_kb,
                      &m.load_peak_kb, &m.detect_peak_kb) == 5) {
        m.scene = s;
        m.variant = v;
      }
    }
    const int rc = pclose(pipe);
    if (rc != 0 || m.scene.empty()) {
      std::fprintf(stderr, "primgrasp_bench: memory run %s,%s failed (status %d)\n", scene.c_str(),
                   variant.c_str(), rc);
      continue;
    }
    std::printf("memory %s %s: before %ld kB, load peak %ld kB, frame peak %ld kB\n",
                m.scene.c_str(), m.variant.c_str(), m.rss_before_kb, m.load_peak_kb,
                m.detect_peak_kb);
    out.push_back(m);
  }
  return out;
}

}  // namespace
}  // namespace bench

int main(int argc, char** argv) {
  std::string report, profile, commit = "unknown", peak, once, memory_scenes, merge, first;
  std::string settings = "primgrasp_bench";
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* flag, std::string& out) {
      const std::string f = std::string(flag) + "=";
      if (a.rfind(f, 0) != 0) return false;
      out = a.substr(f.size());
      return true;
    };
    if (a == "--bench-smoke") {
      bench::set_smoke_mode(true);
    } else if (value("--bench-report", report) || value("--bench-profile", profile) ||
               value("--bench-commit", commit) || value("--bench-peak-memory", peak) ||
               value("--bench-detect-once", once) || value("--bench-first-frame", first) ||
               value("--bench-memory-scenes", memory_scenes) || value("--bench-merge", merge)) {
      continue;
    } else {
      if (a.rfind("--benchmark_out", 0) != 0) settings += " " + a;
      rest.push_back(argv[i]);
    }
  }
  try {
    if (!peak.empty()) return bench::peak_memory_child(peak);
    if (!once.empty()) return bench::detect_once(once);
    if (!first.empty()) return bench::first_frame_child(first);
    int n = static_cast<int>(rest.size());
    benchmark::Initialize(&n, rest.data());
    if (benchmark::ReportUnrecognizedArguments(n, rest.data())) return 2;
    bench::register_pipeline_benchmarks();
    bench::register_stage_benchmarks();
    bench::CollectingReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    // --bench-merge=FILE: an earlier run's JSON joins this one; this run wins on a name in both.
    std::vector<bench::RunRecord> records;
    if (!merge.empty()) {
      std::set<std::string> fresh;
      for (const bench::RunRecord& r : reporter.records()) fresh.insert(r.name);
      std::stringstream files(merge);  // comma-separated; an earlier file loses to a later one
      std::vector<std::vector<bench::RunRecord>> runs;
      for (std::string file; std::getline(files, file, ',');)
        if (!file.empty()) runs.push_back(bench::read_results_json(file));
      for (std::size_t i = 0; i < runs.size(); ++i) {
        std::set<std::string> later = fresh;
        for (std::size_t k = i + 1; k < runs.size(); ++k)
          for (const bench::RunRecord& r : runs[k]) later.insert(r.name);
        for (bench::RunRecord& r : runs[i])
          if (!later.count(r.name)) records.push_back(std::move(r));
      }
    }
    records.insert(records.end(), reporter.records().begin(), reporter.records().end());
    const int errors = bench::print_summary(records);
    if (!report.empty()) {
      bench::ReportInputs in;
      in.output_path = report;
      in.profile_path = profile;
      in.commit = commit;
      in.run_settings = settings;
      in.memory = bench::measure_memory(memory_scenes);
      in.process = bench::measure_processes(bench::self_exe());
      bench::write_report(records, in);
    }
    benchmark::Shutdown();
    return errors == 0 ? 0 : 1;
  } catch (const primgrasp::ConfigError& e) {
    std::fprintf(stderr, "primgrasp_bench: %s\n", e.what());
    return 2;
  } catch (const primgrasp::InputError& e) {
    std::fprintf(stderr, "primgrasp_bench: %s\n", e.what());
    return 3;
  } catch (const primgrasp::PluginError& e) {
    std::fprintf(stderr, "primgrasp_bench: %s\n", e.what());
    return 4;
  } catch (const std::runtime_error& e) {  // e.g. --bench-merge of an unreadable file
    std::fprintf(stderr, "primgrasp_bench: %s\n", e.what());
    return 3;
  }
}
