// The conversion shared by the cloud readers, and the value parsing of their ascii forms.
#include "io/cloud_fields.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace primgrasp::io {
namespace {

// The first element of a field as a double.
double read_number(const std::uint8_t* p, ValueType type) {
  switch (type) {
    case ValueType::kInt8: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case ValueType::kUint8:
      return *p;
    case ValueType::kInt16: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case ValueType::kUint16: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case ValueType::kInt32: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case ValueType::kUint32: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case ValueType::kFloat32: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case ValueType::kFloat64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// A label as stored; negative, fractional or non-finite labels become 0 (unlabelled).
std::uint32_t read_label(const std::uint8_t* p, ValueType type) {
  const double l = read_number(p, type);
  if (!(l >= 0.0) || !(l <= 4294967295.0)) return 0u;
  return static_cast<std::uint32_t>(l);
}

template <typename Int>
bool parse_integer(const char* s, std::uint8_t* out) {
  errno = 0;
  char* end = nullptr;
  if (std::numeric_limits<Int>::is_signed) {
    const long long v = std::strtoll(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE) return false;
    if (v < static_cast<long long>(std::numeric_limits<Int>::min()) ||
        v > static_cast<long long>(std::numeric_limits<Int>::max())) {
      return false;
    }
    const Int x = static_cast<Int>(v);
    std::memcpy(out, &x, sizeof(Int));
  } else {
    if (*s == '-') return false;  // strtoull would wrap it around
    const unsigned long long v = std::strtoull(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE) return false;
    if (v > static_cast<unsigned long long>(std::numeric_limits<Int>::max())) return false;
    const Int x = static_cast<Int>(v);
    std::memcpy(out, &x, sizeof(Int));
  }
  return true;
}

template <typename Float>
bool parse_float(const char* s, std::uint8_t* out) {
  errno = 0;
  char* end = nullptr;
  const Float v = std::is_same<Float, float>::value ? static_cast<Float>(std::strtof(s, &end))
                                                    : static_cast<Float>(std::strtod(s, &end));
  if (end == s || *end != '\0') return false;
  // ERANGE on overflow (refused) and on underflow (a denormal or zero: kept).
  if (errno == ERANGE && std::isinf(v)) return false;
  std::memcpy(out, &v, sizeof(Float));
  return true;
}

}  // namespace

std::size_t size_of(ValueType type) {
  switch (type) {
    case ValueType::kInt8:
    case ValueType::kUint8:
      return 1;
    case ValueType::kInt16:
    case ValueType::kUint16:
      return 2;
    case ValueType::kInt32:
    case ValueType::kUint32:
    case ValueType::kFloat32:
      return 4;
    case ValueType::kFloat64:
      return 8;
  }
  return 0;
}

const CloudField* DecodedCloud::find(const std::string& name) const {
  for (const CloudField& f : fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

const std::uint8_t* DecodedCloud::at(const CloudField& field, std::size_t point) const {
  const FieldValues& v = values[static_cast<std::size_t>(&field - fields.data())];
  return v.base + point * v.stride;
}

PointCloud to_point_cloud(const DecodedCloud& d) {
  const CloudField* const xyz[3] = {d.find("x"), d.find("y"), d.find("z")};
  if (xyz[0] == nullptr || xyz[1] == nullptr || xyz[2] == nullptr) {
    throw FormatError("no x/y/z fields");
  }
  const CloudField* const normal[3] = {d.find("normal_x"), d.find("normal_y"), d.find("normal_z")};
  const bool has_normals = normal[0] != nullptr && normal[1] != nullptr && normal[2] != nullptr;
  const CloudField* color = d.find("rgb");
  if (color == nullptr) color = d.find("rgba");
  if (color != nullptr && size_of(color->type) != 4) color = nullptr;
  const CloudField* label = d.find("label");

  const std::size_t n = d.points();
  PointCloud cloud;
  cloud.width = d.width;
  cloud.height = d.height;
  cloud.points.resize(n);
  if (has_normals) cloud.normals.resize(n);
  if (color != nullptr) cloud.rgb.resize(n);
  if (label != nullptr) cloud.labels.resize(n);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3f q;
    for (int k = 0; k < 3; ++k) {
      q[k] = static_cast<float>(read_number(d.at(*xyz[k], i), xyz[k]->type));
    }
    // An invalid measurement is NaN in all three coordinates (mOSD sets only z to NaN).
    if (std::isnan(q.x()) || std::isnan(q.y()) || std::isnan(q.z())) q.setConstant(nan);
    cloud.points[i] = q;
    if (has_normals) {
      for (int k = 0; k < 3; ++k) {
        cloud.normals[i][k] = static_cast<float>(read_number(d.at(*normal[k], i), normal[k]->type));
      }
    }
    if (color != nullptr) {
      std::uint32_t c;
      std::memcpy(&c, d.at(*color, i), 4);
      cloud.rgb[i] = c & 0xFFFFFFu;
    }
    if (label != nullptr) cloud.labels[i] = read_label(d.at(*label, i), label->type);
  }
  return cloud;
}

bool parse_value(const char* token, std::size_t length, ValueType type, std::uint8_t* out) {
  char buf[256];
  if (length == 0 || length >= sizeof(buf)) return false;
  std::memcpy(buf, token, length);
  buf[length] = '\0';
  switch (type) {
    case ValueType::kInt8:
      return parse_integer<std::int8_t>(buf, out);
    case ValueType::kUint8:
      return parse_integer<std::uint8_t>(buf, out);
    case ValueType::kInt16:
      return parse_integer<std::int16_t>(buf, out);
    case ValueType::kUint16:
      return parse_integer<std::uint16_t>(buf, out);
    case ValueType::kInt32:
      return parse_integer<std::int32_t>(buf, out);
    case ValueType::kUint32:
      return parse_integer<std::uint32_t>(buf, out);
    case ValueType::kFloat32:
      return parse_float<float>(buf, out);
    case ValueType::kFloat64:
      return parse_float<double>(buf, out);
  }
  return false;
}

std::string quoted(const char* text, std::size_t length) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < length && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (length > kMax) out += "...";
  return out + "'";
}

}  // namespace primgrasp::io
