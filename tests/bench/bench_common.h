// Shared state of the benchmark binary: one plugin registry, the default deployment config and
// one Detector reused by every benchmark (as a deployment would reuse it across frames).
#pragma once

#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/registry.h"

namespace bench {

struct Env {
  primgrasp::PluginRegistry registry;
  primgrasp::DeploymentConfig config;
  std::unique_ptr<primgrasp::Detector> detector;
};

Env& env();  // built on first use: default_config() and its plugins

// --bench-smoke: every benchmark runs exactly one iteration, no repetitions.
bool smoke_mode();
void set_smoke_mode(bool on);

// Milliseconds; `slow` benchmarks (the reference pipeline, ~seconds) run a fixed 1 iteration x 3
// repetitions so that `make bench` stays within minutes; the others follow the command line.
benchmark::internal::Benchmark* configure(benchmark::internal::Benchmark* b, bool slow);

void register_pipeline_benchmarks();  // bench_pipeline.cpp: end to end, reference, allocations
void register_stage_benchmarks();     // bench_stages.cpp: one benchmark per stage

}  // namespace bench
