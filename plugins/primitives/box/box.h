// box.h -- the box-like primitive by plane decomposition (paper Sec. IV-B-3); its grasps
// (Table IV) are the box_paper strategy's (plugins/strategies/box_paper).
//
// Tests and static builds use this header directly, without the registry: link
// pg_primitive_box_impl and call
//
//   auto box = primgrasp::make_box({{"max_planes", 4}});
//
// Keys left out take their defaults (box_schema()). Model parameters, in order (base frame,
// metres; docs/primitives-box.md):
//   "centroid" [3]      b_c, the mean of the cluster points
//   "v0" [3]            PCA eigenvector of the smallest eigenvalue (closing direction, Table IV)
//   "v1" [3]            PCA eigenvector of the middle eigenvalue (side faces are normal to it)
//   "obb_center" [3]    centre of the oriented bounding box of the cluster points (the smallest
//                       box with a face on the largest plane)
//   "obb_axes" [9]      its three unit axes, one per row, by decreasing extent (right-handed)
//   "obb_extents" [3]   its full extents along those axes
//   "num_planes" [1]    k, the number of planes found
//   per plane i = 0..k-1, in order of extraction (largest first):
//   "plane_i_centroid" [3]  p_c, the mean of the plane's inliers
//   "plane_i_normal" [3]    n_p, unit, pointing away from b_c (outward)
//   "plane_i_points" [1]    number of inliers
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "primgrasp/plugin.h"
#include "primgrasp/primitive.h"

namespace primgrasp {

// JSON Schema (draft 7) of the `box` config subtree, with every default.
const char* box_schema();

// `config` with every missing key set to its default; keys present are kept.
nlohmann::json box_defaults(const nlohmann::json& config = nlohmann::json::object());

// The plugin factory. Missing keys take their defaults; throws ConfigError naming the key for a
// wrongly typed or out-of-range value (also those the schema already rules out, for callers
// that skip the schema).
std::unique_ptr<Primitive> make_box(const nlohmann::json& config);

// The descriptor exported by pg_primitive_box.so; register it with PluginRegistry::add_static()
// in a static build.
const PluginDescriptor* box_descriptor();

}  // namespace primgrasp
