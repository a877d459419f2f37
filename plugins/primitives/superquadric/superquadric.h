// superquadric.h -- the superquadric primitive: size, shape and pose fitted with Ceres, for the
// objects no sphere, cylinder or box describes (docs/primitives.md, "Superquadric").
//
// Model parameters, in this order (base frame, metres):
//   "center"    [x, y, z]           the superquadric's centre
//   "rotation"  [9]                 rows of R; its columns are the superquadric's x, y, z axes
//   "semi_axes" [a1, a2, a3]        half sizes along x, y, z
//   "exponents" [e1, e2]            shape: e1 along z, e2 in the x-y plane (0.1 square, 1 round)
// Tests and static builds use this header directly: link pg_primitive_superquadric_impl and call
//
//   auto sq = primgrasp::make_superquadric({{"max_iterations", 50}});
//
// Keys left out take their defaults (docs/primitives.md).
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "primgrasp/plugin.h"
#include "primgrasp/primitive.h"

namespace primgrasp {

// JSON Schema (draft 7) of the `superquadric` config subtree, with every default.
const char* superquadric_schema();

// `config` with every missing key set to its default; keys already present are kept.
nlohmann::json superquadric_defaults(const nlohmann::json& config = nlohmann::json::object());

// The plugin factory. Missing keys take their defaults; throws ConfigError for a value the
// schema cannot rule out (size_min >= size_max, exponent_min >= exponent_max, a non-unit or
// zero view_direction, band lo >= hi, a wrongly typed key).
std::unique_ptr<Primitive> make_superquadric(const nlohmann::json& config);

// The descriptor exported by pg_primitive_superquadric.so; for PluginRegistry::add_static().
const PluginDescriptor* superquadric_descriptor();

}  // namespace primgrasp
