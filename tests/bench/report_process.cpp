// The report's "Start-up, first frame and batch" section (report.h, process.h).
#include <cstdio>
#include <sstream>
#include <string>

#include "report.h"

namespace bench {
namespace {

std::string num(const char* f, double v) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// "met", or "**missed** by 2.3x" for a figure that must stay at or below `limit`.
std::string verdict(double value, double limit) {
  if (!std::isfinite(value) || !std::isfinite(limit)) return "not measured";
  return value <= limit ? "met" : "**missed** by " + num("%.1fx", value / limit);
}

}  // namespace

std::string process_section(const ProcessFigures& f, const RunRecord* in_memory_mug) {
  std::ostringstream md;
  md << "## Start-up, first frame and batch\n\n";
  if (!f.measured) {
    md << "Not measured: no `primgrasp` beside the bench binary.\n\n";
    return md.str();
  }
  const double mem = in_memory_mug ? in_memory_mug->cpu_ms : NAN;
  const FirstFrame& lib = f.first_frame;
  const FirstFrame& heap = f.first_frame_heap;
  const double ff = heap.first_ms / heap.steady_ms;
  md << "Each a fresh process (`posix_spawn`, waited for): wall ms from spawn to exit and CPU ms "
        "(user + system) of the child, median of the runs; judged on CPU time, as the rest of "
        "this report (wall time on this shared machine mostly measures the wait for a core). An "
        "empty process (`/bin/true`) takes "
     << num("%.1f", f.empty_process.wall_ms) << " ms wall, " << num("%.1f", f.empty_process.cpu_ms)
     << " ms CPU here (21 runs). In-memory mug: `e2e/primgrasp/mug` above, " << num("%.1f", mem)
     << " ms CPU.\n\n"
     << "| target | measured | |\n|---|---|---|\n"
     << "| `primgrasp --help` ≤ 20 ms | " << num("%.1f", f.help.wall_ms) << " ms wall, "
     << num("%.1f", f.help.cpu_ms) << " ms CPU (21 runs) | " << verdict(f.help.cpu_ms, 20) << " |\n"
     << "| `primgrasp detect mug.pcd` as a whole process ≤ 2x the in-memory frame | "
     << num("%.1f", f.detect_mug.wall_ms) << " ms wall, " << num("%.1f", f.detect_mug.cpu_ms)
     << " ms CPU (5 runs): " << num("%.1fx", f.detect_mug.cpu_ms / mem) << " (CPU) | "
     << verdict(f.detect_mug.cpu_ms, 2 * mem) << " |\n"
     << "| first frame of a process ≤ 1.5x the steady state | mug, `Detector::detect` CPU ms, "
        "with the CLI's heap policy: first "
     << num("%.1f", heap.first_ms) << ", then " << num("%.1f", heap.steady_ms) << ": "
     << num("%.2fx", ff) << "; the library alone: " << num("%.1f", lib.first_ms) << ", then "
     << num("%.1f", lib.steady_ms) << ": " << num("%.2fx", lib.first_ms / lib.steady_ms)
     << " (5 processes each) | " << verdict(ff, 1.5) << " |\n"
     << "| batch mode per frame ≤ 1.2x the in-memory frame | `detect --list` of " << f.batch_frames
     << " links to the mug: CPU per frame (file, detection, JSON, write) "
     << num("%.1f", f.batch_frame_cpu_ms) << " ms, " << num("%.2fx", f.batch_frame_cpu_ms / mem)
     << " the in-memory frame; the CLI's medians per frame (wall): load "
     << num("%.1f", f.batch_load_ms) << ", detect " << num("%.1f", f.batch_detect_ms) << ", total "
     << num("%.1f", f.batch_total_ms) << " ms | " << verdict(f.batch_frame_cpu_ms, 1.2 * mem)
     << " |\n\n"
     << "The first-frame rows: `primgrasp_bench --bench-first-frame=mug`, a fresh process that "
        "builds the detector, loads the scene, and times its first detection and the next five "
        "(process CPU time); with `,heap` it first sets the heap policy `primgrasp detect` "
        "sets (hosts/cli/heap/heap.h: freed memory kept for reuse, one heap reserve asked for "
        "transparent huge pages), which a host embedding the library chooses for itself. The "
        "batch row's CPU per frame is what a run of "
     << f.batch_frames << " frames takes beyond a run of one, divided by " << f.batch_frames - 1
     << " (median of 3 pairs of runs). In the whole-process row, what a process adds to the "
        "frame is mostly loading the core and the default plugins, which link PCL's common and "
        "sample_consensus libraries only.\n\n";
  return md.str();
}

}  // namespace bench
