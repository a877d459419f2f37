// Whole-process figures (docs/performance.md, "Start-up, first frame and batch"): each measured
// by running a fresh process, the `primgrasp` CLI beside the bench binary or the bench binary
// itself in a child mode.
#pragma once

#include <cmath>
#include <string>

namespace bench {

struct ProcessTime {
  double wall_ms = NAN;  // median over the runs, spawn to exit
  double cpu_ms = NAN;   // median user + system time of the child
};

struct FirstFrame {
  double first_ms = NAN;   // CPU ms of the first detection of a fresh process (median)
  double steady_ms = NAN;  // CPU ms of the next 5 (median of their medians)
};

struct ProcessFigures {
  bool measured = false;        // false: no `primgrasp` beside the bench binary
  ProcessTime empty_process;    // /bin/true: what spawning a process costs here
  ProcessTime help;             // primgrasp --help
  ProcessTime detect_mug;       // primgrasp detect mug.pcd --output /dev/null
  FirstFrame first_frame;       // the library alone
  FirstFrame first_frame_heap;  // with the CLI's heap policy (hosts/cli/heap/heap.h)
  int batch_frames = 0;         // primgrasp detect --list of that many links to the mug
  double batch_load_ms = NAN;   // the CLI's own medians per frame (wall)
  double batch_detect_ms = NAN;
  double batch_total_ms = NAN;
  double batch_frame_cpu_ms = NAN;  // the CPU ms one more frame adds to the batch process
};

// Runs the processes (a few seconds). `self`: this binary's path (for its child modes).
ProcessFigures measure_processes(const std::string& self);

// `primgrasp_bench --bench-first-frame=SCENE[,heap]`: prints "first_frame MS steady MS".
int first_frame_child(const std::string& arg);

}  // namespace bench
