// The PLY reader (ply.h): the header, the size check, and the elements in order.
#include "io/ply.h"

#include <algorithm>
#include <cstring>
#include <optional>

namespace primgrasp::io {
namespace {

enum class PlyFormat { kAscii, kLittle, kBig };

struct Property {
  std::string name;
  ValueType type = ValueType::kFloat32;
  bool list = false;
  ValueType count_type = ValueType::kUint8;  // of a list
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;
  std::size_t data_line = 0;  // of end_header
};

using Tokens = std::vector<std::string_view>;

void split(std::string_view line, Tokens* out) {
  out->clear();
  std::size_t i = 0;
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !blank(line[i])) ++i;
    if (i > start) out->push_back(line.substr(start, i - start));
  }
}

std::string text(std::string_view s) {
  return quoted(s.data(), s.size());
}

std::optional<ValueType> type_named(std::string_view t) {
  if (t == "char" || t == "int8") return ValueType::kInt8;
  if (t == "uchar" || t == "uint8") return ValueType::kUint8;
  if (t == "short" || t == "int16") return ValueType::kInt16;
  if (t == "ushort" || t == "uint16") return ValueType::kUint16;
  if (t == "int" || t == "int32") return ValueType::kInt32;
  if (t == "uint" || t == "uint32") return ValueType::kUint32;
  if (t == "float" || t == "float32") return ValueType::kFloat32;
  if (t == "double" || t == "float64") return ValueType::kFloat64;
  return std::nullopt;
}

bool is_integer(ValueType t) {
  return t != ValueType::kFloat32 && t != ValueType::kFloat64;
}

class HeaderParser {
 public:
  PlyHeader parse(std::string_view all) {
    const std::string_view bytes = all.substr(0, kMaxPlyHeaderBytes);
    std::size_t pos = 0;
    while (pos < bytes.size()) {
      const std::size_t end = bytes.find('\n', pos);
      if (end == std::string_view::npos) break;
      ++line_;
      split(bytes.substr(pos, end - pos), &tokens_);
      pos = end + 1;
      if (line_ == 1) {
        if (tokens_.size() != 1 || tokens_[0] != "ply") {
          throw FormatError("not a PLY file: line 1 is " + text(bytes.substr(0, end)) +
                            " (expected 'ply')");
        }
        continue;
      }
      if (keyword()) return finish(pos);
    }
    if (line_ == 0) {
      throw FormatError("not a PLY file: it does not start with a 'ply' line");
    }
    throw FormatError(bytes.size() < all.size() ? "no end_header in the first " +
                                                      std::to_string(kMaxPlyHeaderBytes) + " bytes"
                                                : "header ends without end_header");
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw FormatError("header line " + std::to_string(line_) + ": " + why);
  }

  // True at end_header.
  bool keyword() {
    if (tokens_.empty()) return false;
    const std::string_view key = tokens_[0];
    if (key == "comment" || key == "obj_info") return false;
    if (key == "format") {
      format();
    } else if (key == "element") {
      element();
    } else if (key == "property") {
      property();
    } else if (key == "end_header") {
      return true;
    } else {
      fail("unknown keyword " + text(key) +
           " (expected format, element, property, comment, obj_info or end_header)");
    }
    return false;
  }

  void format() {
    if (have_format_) fail("a second format line");
    have_format_ = true;
    if (tokens_.size() != 3 || tokens_[2] != "1.0") {
      fail("expected `format ascii|binary_little_endian|binary_big_endian 1.0`");
    }
    const std::string_view f = tokens_[1];
    if (f == "ascii") {
      header_.format = PlyFormat::kAscii;
    } else if (f == "binary_little_endian") {
      header_.format = PlyFormat::kLittle;
    } else if (f == "binary_big_endian") {
      header_.format = PlyFormat::kBig;
    } else {
      fail("format " + text(f) + " is not ascii, binary_little_endian or binary_big_endian");
    }
  }

  void element() {
    std::uint64_t count = 0;
    bool ok = tokens_.size() == 3 && !tokens_[2].empty() && tokens_[2].size() <= 10;
    for (std::size_t i = 0; ok && i < tokens_[2].size(); ++i) {
      const char c = tokens_[2][i];
      ok = c >= '0' && c <= '9';
      count = count * 10 + static_cast<std::uint64_t>(c - '0');
    }
    if (!ok || count > 4294967295u) {
      fail("expected `element NAME COUNT` with a count from 0 to 4294967295, got " +
           (tokens_.size() == 3 ? text(tokens_[2]) : std::to_string(tokens_.size()) + " words"));
    }
    for (const Element& e : header_.elements) {
      if (e.name == tokens_[1]) fail("element " + text(tokens_[1]) + " declared twice");
    }
    header_.elements.push_back({std::string(tokens_[1]), count, {}});
  }

  void property() {
    if (header_.elements.empty()) fail("a property before any element");
    Property p;
    if (tokens_.size() == 5 && tokens_[1] == "list") {
      const auto ct = type_named(tokens_[2]);
      const auto it = type_named(tokens_[3]);
      if (!ct || !is_integer(*ct))
        fail("list count type " + text(tokens_[2]) + " is not an integer type");
      if (!it) fail("unknown list item type " + text(tokens_[3]));
      p = {std::string(tokens_[4]), *it, true, *ct};
    } else if (tokens_.size() == 3) {
      const auto t = type_named(tokens_[1]);
      if (!t) fail("unknown property type " + text(tokens_[1]));
      p = {std::string(tokens_[2]), *t, false, ValueType::kUint8};
    } else {
      fail("expected `property TYPE NAME` or `property list COUNT_TYPE ITEM_TYPE NAME`");
    }
    std::vector<Property>& props = header_.elements.back().properties;
    if (std::any_of(props.begin(), props.end(),
                    [&](const Property& q) { return q.name == p.name; })) {
      fail("property " + text(p.name) + " declared twice");
    }
    props.push_back(std::move(p));
  }

  PlyHeader finish(std::size_t data_offset) {
    if (!have_format_) throw FormatError("header has no format line");
    for (const Element& e : header_.elements) {
      if (e.properties.empty() && e.count > 0) {
        throw FormatError("header: element " + text(e.name) + " has no properties");
      }
    }
    header_.data_offset = data_offset;
    header_.data_line = line_;
    return std::move(header_);
  }

  PlyHeader header_;
  Tokens tokens_;
  std::size_t line_ = 0;
  bool have_format_ = false;
};

// Where a vertex property goes in the decoded row: byte offset and width (a colour channel
// is one byte of the packed rgb).
struct Slot {
  std::int64_t offset = -1;  // -1: not kept
  bool channel = false;      // a uchar colour channel
};

// The decoded vertex layout: the kept fields and each property's slot.
struct VertexLayout {
  std::vector<CloudField> fields;
  std::vector<Slot> slots;  // per property of the vertex element
  std::uint32_t step = 0;
};

VertexLayout layout_of(const Element& vertex) {
  VertexLayout out;
  out.slots.resize(vertex.properties.size());
  const auto add = [&](const std::string& name, ValueType type) {
    out.fields.push_back({name, out.step, type, 1});
    out.step += static_cast<std::uint32_t>(size_of(type));
    return static_cast<std::int64_t>(out.fields.back().offset);
  };
  const auto index_of = [&](const char* name) -> std::int64_t {
    for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
      if (vertex.properties[i].name == name && !vertex.properties[i].list)
        return static_cast<std::int64_t>(i);
    }
    return -1;
  };
  const char* const kept[][2] = {{"x", "x"},
                                 {"y", "y"},
                                 {"z", "z"},
                                 {"nx", "normal_x"},
                                 {"ny", "normal_y"},
                                 {"nz", "normal_z"},
                                 {"normal_x", "normal_x"},
                                 {"normal_y", "normal_y"},
                                 {"normal_z", "normal_z"},
                                 {"label", "label"}};
  for (const auto& k : kept) {
    const std::int64_t i = index_of(k[0]);
    if (i < 0) continue;
    bool taken = false;
    for (const CloudField& f : out.fields) taken = taken || f.name == k[1];
    if (taken) continue;  // nx and normal_x both given: the first wins
    out.slots[static_cast<std::size_t>(i)].offset = add(k[1], vertex.properties[i].type);
  }
  const std::int64_t r = index_of("red"), g = index_of("green"), b = index_of("blue");
  const bool uchar = r >= 0 && g >= 0 && b >= 0 && vertex.properties[r].type == ValueType::kUint8 &&
                     vertex.properties[g].type == ValueType::kUint8 &&
                     vertex.properties[b].type == ValueType::kUint8;
  if (uchar) {  // packed as 0x00RRGGBB, little-endian: blue first
    const std::int64_t at = add("rgb", ValueType::kUint32);
    out.slots[static_cast<std::size_t>(b)] = {at, true};
    out.slots[static_cast<std::size_t>(g)] = {at + 1, true};
    out.slots[static_cast<std::size_t>(r)] = {at + 2, true};
  }
  return out;
}

std::uint64_t min_row_bytes(const Element& e, bool ascii) {
  std::uint64_t n = 0;
  for (const Property& p : e.properties) {
    n += ascii ? 2 : size_of(p.list ? p.count_type : p.type);
  }
  return n;
}

// Reads the elements one after the other.
class Body {
 public:
  Body(const PlyHeader& h, std::string_view bytes) : h_(h), bytes_(bytes), pos_(h.data_offset) {}

  void read(const VertexLayout& layout, std::uint8_t* vertices) {
    line_ = h_.data_line;
    for (const Element& e : h_.elements) {
      const bool is_vertex = e.name == "vertex";
      for (std::uint64_t i = 0; i < e.count; ++i) {
        std::uint8_t* row = is_vertex ? vertices + i * layout.step : nullptr;
        instance(e, is_vertex ? &layout : nullptr, row);
      }
    }
    if (h_.format == PlyFormat::kAscii) {
      if (next_line()) fail("more data after the last element");
    }
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    if (h_.format == PlyFormat::kAscii) {
      throw FormatError("ascii data line " + std::to_string(line_) + ": " + why);
    }
    throw FormatError("binary data at byte " + std::to_string(pos_) + ": " + why);
  }

  bool next_line() {
    while (pos_ < bytes_.size()) {
      std::size_t end = bytes_.find('\n', pos_);
      if (end == std::string_view::npos) end = bytes_.size();
      ++line_;
      split(bytes_.substr(pos_, end - pos_), &tokens_);
      pos_ = end + 1;
      if (!tokens_.empty()) return true;
    }
    return false;
  }

  // One value into `out` (size_of(type) bytes, host order).
  void value(ValueType type, const std::string& what, std::uint8_t* out) {
    if (h_.format == PlyFormat::kAscii) {
      if (token_ == tokens_.size()) fail("`" + what + "`: the line ends before it");
      const std::string_view t = tokens_[token_++];
      if (!parse_value(t.data(), t.size(), type, out)) {
        fail("`" + what + "`: " + text(t) + " is not a " +
             (is_integer(type) ? "integer of its type" : "number"));
      }
      return;
    }
    const std::size_t n = size_of(type);
    if (bytes_.size() - std::min(bytes_.size(), pos_) < n)
      fail("the file ends inside `" + what + "`");
    std::memcpy(out, bytes_.data() + pos_, n);
    if (h_.format == PlyFormat::kBig) std::reverse(out, out + n);
    pos_ += n;
  }

  std::uint64_t list_count(const Property& p, const std::string& what) {
    std::uint8_t raw[8] = {};
    value(p.count_type, what, raw);
    std::int64_t count = 0;
    switch (p.count_type) {
      case ValueType::kInt8:
        count = static_cast<std::int8_t>(raw[0]);
        break;
      case ValueType::kUint8:
        count = raw[0];
        break;
      case ValueType::kInt16: {
        std::int16_t v;
        std::memcpy(&v, raw, 2);
        count = v;
        break;
      }
      case ValueType::kUint16: {
        std::uint16_t v;
        std::memcpy(&v, raw, 2);
        count = v;
        break;
      }
      case ValueType::kInt32: {
        std::int32_t v;
        std::memcpy(&v, raw, 4);
        count = v;
        break;
      }
      default: {
        std::uint32_t v;
        std::memcpy(&v, raw, 4);
        count = v;
        break;
      }
    }
    if (count < 0) fail("`" + what + "`: a list of " + std::to_string(count) + " items");
    const std::uint64_t left = bytes_.size() - std::min(bytes_.size(), pos_);
    const std::uint64_t per = h_.format == PlyFormat::kAscii ? 2 : size_of(p.type);
    if (static_cast<std::uint64_t>(count) * per > left + 1) {
      fail("`" + what + "`: a list of " + std::to_string(count) +
           " items, more than the file holds");
    }
    return static_cast<std::uint64_t>(count);
  }

  void instance(const Element& e, const VertexLayout* layout, std::uint8_t* row) {
    if (h_.format == PlyFormat::kAscii) {
      if (!next_line())
        fail("the file ends before all " + std::to_string(e.count) + " `" + e.name + "` rows");
      token_ = 0;
    }
    std::uint8_t scratch[8];
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const Property& p = e.properties[k];
      const std::string what = e.name + "." + p.name;
      if (p.list) {
        const std::uint64_t n = list_count(p, what);
        for (std::uint64_t j = 0; j < n; ++j) value(p.type, what, scratch);
        continue;
      }
      value(p.type, what, scratch);
      if (layout == nullptr || layout->slots[k].offset < 0) continue;
      const Slot& s = layout->slots[k];
      std::memcpy(row + s.offset, scratch, s.channel ? 1 : size_of(p.type));
    }
    if (h_.format == PlyFormat::kAscii && token_ != tokens_.size()) {
      fail("expected one `" + e.name + "` per line, got " +
           std::to_string(tokens_.size() - token_) + " more values");
    }
  }

  const PlyHeader& h_;
  std::string_view bytes_;
  std::size_t pos_;
  std::size_t line_ = 0;
  Tokens tokens_;
  std::size_t token_ = 0;
};

const Element& vertex_element(const PlyHeader& h) {
  for (const Element& e : h.elements) {
    if (e.name == "vertex") return e;
  }
  throw FormatError("no `vertex` element in the header");
}

std::uint64_t min_bytes(const PlyHeader& h) {
  const bool ascii = h.format == PlyFormat::kAscii;
  std::uint64_t n = 0;
  for (const Element& e : h.elements) n += e.count * min_row_bytes(e, ascii);
  return ascii && n > 0 ? n - 1 : n;
}

}  // namespace

std::uint64_t ply_min_bytes(std::string_view header_bytes) {
  const PlyHeader h = HeaderParser().parse(header_bytes);
  return h.data_offset + min_bytes(h);
}

DecodedCloud decode_ply(std::string_view bytes) {
  const PlyHeader h = HeaderParser().parse(bytes);
  const Element& vertex = vertex_element(h);
  for (const char* axis : {"x", "y", "z"}) {
    if (std::none_of(vertex.properties.begin(), vertex.properties.end(),
                     [&](const Property& p) { return p.name == axis && !p.list; })) {
      throw FormatError("no x/y/z properties in the `vertex` element");
    }
  }
  if (vertex.count == 0) throw FormatError("empty cloud (0 points)");
  const std::uint64_t need = min_bytes(h);
  const std::uint64_t body = bytes.size() - h.data_offset;
  if (body < need) {
    throw FormatError("data of " + std::to_string(body) + " bytes is shorter than the " +
                      std::to_string(need) + " that the header's element counts need at least");
  }
  const VertexLayout layout = layout_of(vertex);
  DecodedCloud d;
  d.fields = layout.fields;
  d.width = static_cast<std::uint32_t>(vertex.count);
  d.height = 1;
  // Bounded: the check above makes count <= body / (2 bytes per property).
  d.storage.assign(static_cast<std::size_t>(vertex.count * layout.step), 0);
  Body(h, bytes).read(layout, d.storage.data());
  for (const CloudField& f : d.fields)
    d.values.push_back({d.storage.data() + f.offset, layout.step});
  return d;
}

}  // namespace primgrasp::io
