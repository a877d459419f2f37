// Internal: a decoded point cloud file before it becomes a PointCloud -- its fields (PCD names
// and PCL's numeric types) and where each field's values are, so that the readers (PCD in all
// three encodings, PLY) share one conversion and the tests can compare them with PCL's reader.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "primgrasp/cloud.h"

namespace primgrasp::io {

// A file that is not what its format says. The message is the reason alone ("header line 5:
// ..."); load_cloud() puts the path in front.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// PCL's PCLPointField numbering, so that a test can compare the two directly.
enum class ValueType : std::uint8_t {
  kInt8 = 1,
  kUint8 = 2,
  kInt16 = 3,
  kUint16 = 4,
  kInt32 = 5,
  kUint32 = 6,
  kFloat32 = 7,
  kFloat64 = 8,
};

std::size_t size_of(ValueType type);

struct CloudField {
  std::string name;
  std::uint32_t offset = 0;  // in the row-major point (PCD: as the header's SIZE x COUNT add up)
  ValueType type = ValueType::kFloat32;
  std::uint32_t count = 1;
};

// A field's values: the first element of point i is at base + i * stride.
struct FieldValues {
  const std::uint8_t* base = nullptr;
  std::size_t stride = 0;
};

struct DecodedCloud {
  std::vector<CloudField> fields;
  std::vector<FieldValues> values;  // one per field
  std::uint32_t width = 0;
  std::uint32_t height = 1;
  std::vector<std::uint8_t> storage;  // what `values` points into, unless it is the input bytes

  std::size_t points() const { return static_cast<std::size_t>(width) * height; }
  const CloudField* find(const std::string& name) const;
  const std::uint8_t* at(const CloudField& field, std::size_t point) const;
};

// The PointCloud of a decoded file: x y z (required, any numeric type), normal_x/y/z, rgb or
// rgba (4 bytes, the low 24 bits 0xRRGGBB), label. A point with a NaN coordinate becomes NaN in
// all three. Throws FormatError without x/y/z.
PointCloud to_point_cloud(const DecodedCloud& decoded);

// One token of an ascii file as a value of `type`, written to `out` (size_of(type) bytes).
// Floats: what strtof/strtod read completely (nan and inf included), refusing overflow.
// Integers: decimal, in the type's range. False when the token is not such a value.
bool parse_value(const char* token, std::size_t length, ValueType type, std::uint8_t* out);

// "'abc'" for messages: the token quoted, cut to 40 characters, unprintable bytes as '?'.
std::string quoted(const char* text, std::size_t length);

}  // namespace primgrasp::io
