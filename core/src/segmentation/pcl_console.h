// PCL writes its own diagnostics (RANSAC's "[pcl::SampleConsensusModelPlane::isSampleGood]",
// search warnings) to stderr; the library speaks only through primgrasp/log.h.
#pragma once

namespace primgrasp::internal {

// Sets PCL's console verbosity to L_ALWAYS (nothing printed). Idempotent and cheap.
void quiet_pcl_console();

}  // namespace primgrasp::internal
