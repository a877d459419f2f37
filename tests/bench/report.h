// Collects the benchmark results of the run, prints the side-by-side summary, and writes
// docs/performance.md with its SVG plot (`make bench`).
#pragma once

#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "process.h"

namespace bench {

struct RunRecord {
  std::string name;       // as registered, e.g. "e2e/primgrasp/mug"
  std::string aggregate;  // "" for a repetition, else "mean", "median", "stddev", "cv"
  double real_ms = 0.0;
  double cpu_ms = 0.0;
  long long iterations = 0;
  bool error = false;
  std::string error_message;
  std::map<std::string, double> counters;
};

// A console reporter that also keeps every run.
class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override;
  const std::vector<RunRecord>& records() const { return records_; }

 private:
  std::vector<RunRecord> records_;
};

// The median of a benchmark's repetitions, or its only run; nullptr when it did not run.
const RunRecord* median_of(const std::vector<RunRecord>& records, const std::string& name);

// The runs of an earlier `--benchmark_out=FILE --benchmark_out_format=json` of this binary
// (to write one report from several runs, e.g. a re-run of a few benchmarks). Throws
// std::runtime_error naming the file when it cannot be read.
std::vector<RunRecord> read_results_json(const std::string& path);

struct PeakMemory {
  std::string scene, variant;
  long rss_before_kb = -1;   // resident after loading the scene and building the detector
  long load_peak_kb = -1;    // VmHWM up to then (plugins, file parse)
  long detect_peak_kb = -1;  // VmHWM during the one detection (reset before it)
};

// Prints the table (scene, points, primgrasp, references, ratios) and the last line
// "bench summary: N benchmarks, E errors" that the smoke test looks for. Returns E.
int print_summary(const std::vector<RunRecord>& records);

struct ReportInputs {
  std::string output_path;   // docs/performance.md; the SVG is written beside it
  std::string profile_path;  // callgrind_annotate output, may be empty
  std::string commit;
  std::string run_settings;  // how the benchmark was invoked (for the record)
  std::vector<PeakMemory> memory;
  ProcessFigures process;  // start-up, first frame, batch (process.h)
};

// The "Start-up, first frame and batch" section; `in_memory_mug` is e2e/primgrasp/mug or null.
std::string process_section(const ProcessFigures& figures, const RunRecord* in_memory_mug);
void write_report(const std::vector<RunRecord>& records, const ReportInputs& inputs);

}  // namespace bench
