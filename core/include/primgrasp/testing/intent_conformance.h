// primgrasp/testing/intent_conformance.h -- the checks every intent_scorer plugin must pass
// (primgrasp/intent_scorer.h). Installed beside conformance.h and compiled into the same
// library, primgrasp::conformance; like its check_*() functions these return a list of
// violations and never fail a test themselves.
//
//   const auto r = primgrasp::testing::check_intent_scorer(*scorer);
//   EXPECT_TRUE(r.passed()) << r.message();
#pragma once

#include "primgrasp/intent_scorer.h"
#include "primgrasp/plugin.h"
#include "primgrasp/testing/conformance.h"

namespace primgrasp::testing {

// Descriptor of an intent scorer: ABI version, kind, a name [a-z0-9_]+, x.y.z version, schema
// text, make_intent_scorer set and no other factory.
CheckResult check_intent_scorer_descriptor(const PluginDescriptor* d);

// Behaviour: on 6 random candidates and a 60-sample approach (and with 0 candidates, which must
// not crash), every confidence is finite and in [0, 1]; a fresh reset() replays identically
// (the state buffer is all the state); the first sample after reset() placed exactly on a
// candidate's pose ranks that candidate first.
CheckResult check_intent_scorer(const IntentScorer& scorer, unsigned seed = 5);

}  // namespace primgrasp::testing
