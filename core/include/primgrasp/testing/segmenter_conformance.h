// primgrasp/testing/segmenter_conformance.h -- the checks every segmenter plugin must pass
// (primgrasp/segmenter.h), compiled into primgrasp::conformance beside conformance.h; like its
// check_*() functions these return a list of violations and never fail a test themselves.
//
//   const auto r = primgrasp::testing::check_segmenter(*segmenter);
//   EXPECT_TRUE(r.passed()) << r.message();
#pragma once

#include <string>

#include "primgrasp/plugin.h"
#include "primgrasp/segmenter.h"
#include "primgrasp/testing/conformance.h"

namespace primgrasp::testing {

// Descriptor of a segmenter: ABI version, kind, a name [a-z0-9_]+, x.y.z version, a documented
// schema, make_segmenter set and no other factory.
CheckResult check_segmenter_descriptor(const PluginDescriptor* d);

// Behaviour: no candidates gives no cluster; three boxes 12 cm apart on a table -- unorganized
// without colour, and organized with colour -- come out as three clusters, each box whole and
// alone; every output follows the rules of primgrasp/segmenter.h; a second run on the same input
// (with the output buffer holding the first run's clusters) gives the same clusters; name() is
// the descriptor's name when `name` is given.
CheckResult check_segmenter(const Segmenter& seg, const std::string& name = "");

}  // namespace primgrasp::testing
