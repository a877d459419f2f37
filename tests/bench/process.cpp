// Whole-process figures for the report: the CLI's start-up, a detection as a whole process, the
// first frame of a fresh process against its steady state, and batch detection per frame.
#include "process.h"

#include <spawn.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench_common.h"
#include "scenes.h"
#if PRIMGRASP_BENCH_HEAP_POLICY
#include "heap.h"
#endif

extern char** environ;

namespace bench {
namespace {

namespace fs = std::filesystem;

struct ChildRun {
  int status = -1;
  double wall_ms = 0.0;
  double cpu_ms = 0.0;  // user + system of the child
};

// Runs argv with stdout and stderr to the given files (empty: /dev/null).
ChildRun run_child(const std::vector<std::string>& args, const std::string& out_file = "",
                   const std::string& err_file = "", const std::string& in_file = "") {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, in_file.empty() ? "/dev/null" : in_file.c_str(),
                                   O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_file.empty() ? "/dev/null" : out_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_file.empty() ? "/dev/null" : err_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ChildRun run;
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) == 0) {
    rusage usage{};
    int status = 0;
    if (wait4(pid, &status, 0, &usage) == pid) {
      run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      run.cpu_ms = (usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) * 1e3 +
                   (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-3;
    }
  }
  run.wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  posix_spawn_file_actions_destroy(&actions);
  return run;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Median wall and CPU time of `runs` runs of args; NAN when one fails.
ProcessTime time_process(const std::vector<std::string>& args, int runs) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < runs; ++i) {
    const ChildRun r = run_child(args);
    if (r.status != 0) return {};
    wall.push_back(r.wall_ms);
    cpu.push_back(r.cpu_ms);
  }
  return {median(wall), median(cpu)};
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// primgrasp detect --list of `frames` links to `cloud` in `dir`: the run, its stderr in err.
ChildRun run_batch(const std::string& cli, const std::string& cloud, int frames,
                   const fs::path& dir, std::string& err) {
  fs::remove_all(dir);
  fs::create_directories(dir / "out");
  std::ofstream list(dir / "list.txt");
  for (int i = 0; i < frames; ++i) {
    const fs::path link = dir / ("frame" + std::to_string(i) + ".pcd");
    fs::create_symlink(cloud, link);
    list << link.string() << "\n";
  }
  list.close();
  const ChildRun r = run_child(
      {cli, "detect", "--list", (dir / "list.txt").string(), "--output", (dir / "out").string()},
      "", (dir / "stderr.txt").string());
  err = slurp(dir / "stderr.txt");
  return r;
}

// Batch detection on the mug: the CLI's own medians per frame (wall) from a run of `frames`,
// and the CPU time a frame adds, (CPU of `frames` - CPU of 1) / (frames - 1), median of 3.
void measure_batch(const std::string& cli, const std::string& mug, int frames, ProcessFigures& f) {
  const fs::path dir =
      fs::temp_directory_path() / ("primgrasp_bench_batch_" + std::to_string(getpid()));
  std::vector<double> added;
  for (int rep = 0; rep < 3; ++rep) {
    std::string err, err1;
    const ChildRun many = run_batch(cli, mug, frames, dir, err);
    const ChildRun one = run_batch(cli, mug, 1, dir, err1);
    if (many.status != 0 || one.status != 0) break;
    added.push_back((many.cpu_ms - one.cpu_ms) / (frames - 1));
    const std::size_t at = err.find("median per frame: ");
    double load = NAN, detect = NAN, total = NAN;
    if (rep == 0 && at != std::string::npos &&
        std::sscanf(err.c_str() + at, "median per frame: load %lf ms, detect %lf ms, total %lf ms",
                    &load, &detect, &total) == 3) {
      f.batch_frames = frames;
      f.batch_load_ms = load;
      f.batch_detect_ms = detect;
      f.batch_total_ms = total;
    }
  }
  f.batch_frame_cpu_ms = median(added);
  fs::remove_all(dir);
}

// `--bench-first-frame=SCENE[,heap]` children: the first frame's and the steady frames' CPU
// times, without and with the CLI's heap policy.
void measure_first_frame(const std::string& self, int processes, bool heap, FirstFrame& f) {
  std::vector<double> first, steady;
  const std::string out =
      (fs::temp_directory_path() / ("primgrasp_bench_first_" + std::to_string(getpid()) + ".txt"))
          .string();
  for (int i = 0; i < processes; ++i) {
    const std::string arg = std::string("--bench-first-frame=mug") + (heap ? ",heap" : "");
    if (run_child({self, arg}, out).status != 0) continue;
    double a = NAN, b = NAN;
    if (std::sscanf(slurp(out).c_str(), "first_frame %lf steady %lf", &a, &b) == 2) {
      first.push_back(a);
      steady.push_back(b);
    }
  }
  fs::remove(out);
  f.first_ms = median(first);
  f.steady_ms = median(steady);
}

double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

}  // namespace

int first_frame_child(const std::string& arg) {
  const std::string scene = arg.substr(0, arg.find(','));
  if (arg.size() > scene.size()) {  // ",heap": what `primgrasp detect` does first
#if PRIMGRASP_BENCH_HEAP_POLICY
    primgrasp::cli::prepare_heap();
#else
    std::fprintf(stderr, "primgrasp_bench: built without the CLI's heap policy\n");
    return 2;
#endif
  }
  const SceneSpec* spec = child_scene(scene);
  if (spec == nullptr) return 3;
  const auto cloud = load_scene(*spec);
  const primgrasp::Detector& detector = *env().detector;
  double t0 = process_cpu_ms();
  primgrasp::Detection d = detector.detect(*cloud);
  const double first = process_cpu_ms() - t0;
  benchmark::DoNotOptimize(d);
  std::vector<double> steady;
  for (int i = 0; i < 5; ++i) {
    t0 = process_cpu_ms();
    primgrasp::Detection again = detector.detect(*cloud);
    steady.push_back(process_cpu_ms() - t0);
    benchmark::DoNotOptimize(again);
  }
  std::printf("first_frame %.3f steady %.3f\n", first, median(steady));
  return 0;
}

ProcessFigures measure_processes(const std::string& self) {
  ProcessFigures f;
  const std::string cli = (fs::path(self).parent_path() / "primgrasp").string();
  if (!fs::exists(cli)) return f;
  f.measured = true;
  f.empty_process = time_process({"/bin/true"}, 21);
  f.help = time_process({cli, "--help"}, 21);
  const SceneSpec* mug = find_scene("mug");
  if (!mug || !scene_available(*mug)) return f;
  f.detect_mug = time_process({cli, "detect", mug->path, "--output", "/dev/null"}, 5);
  measure_first_frame(self, 5, false, f.first_frame);
  measure_first_frame(self, 5, true, f.first_frame_heap);
  measure_batch(cli, mug->path, 10, f);
  return f;
}

}  // namespace bench
