// Reading a teleoperated end-effector trajectory (docs/intent.md, "Trajectory files"):
// CSV rows t,x,y,z,qx,qy,qz,qw (base frame of the detection; an optional header line; '#'
// comments and blank lines skipped), or JSON lines {"t":..,"x":..,..,"qw":..}.
#pragma once

#include <string>
#include <vector>

#include "primgrasp/intent_scorer.h"

namespace primgrasp::cli {

struct TrajectorySample {
  EndEffectorSample sample;
  int line = 0;  // 1-based line in the file
};

// Throws InputError "trajectory 'f.csv' line 7: ..." for an unreadable file, a malformed row or
// a file without samples. Values are not checked here (the tracker rejects NaN poses).
std::vector<TrajectorySample> read_trajectory(const std::string& path);

}  // namespace primgrasp::cli
