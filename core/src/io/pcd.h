// Internal: the PCD reader (ascii, binary, binary_compressed; PCD v0.5-0.7 headers), on bytes.
//
// Nothing is allocated before it is checked against the bytes that are there: the header's
// counts must fit in the data that follows (binary: POINTS x point size; binary_compressed: the
// stored sizes, the uncompressed one at most what LZF can expand the compressed one to; ascii:
// at least two bytes per value), so a lying header costs nothing.
#pragma once

#include <cstdint>
#include <string_view>

#include "io/cloud_fields.h"

namespace primgrasp::io {

enum class PcdEncoding { kAscii, kBinary, kBinaryCompressed };

struct PcdHeader {
  std::vector<CloudField> fields;  // in header order, offsets as SIZE x COUNT add up
  std::uint32_t point_step = 0;    // bytes of one point, "_" padding fields included
  std::uint32_t width = 0;
  std::uint32_t height = 1;
  PcdEncoding encoding = PcdEncoding::kAscii;
  std::size_t data_offset = 0;  // the first byte after the DATA line
  std::size_t data_line = 0;    // 1-based line number of the DATA line

  std::uint64_t points() const { return std::uint64_t{width} * height; }
  std::uint64_t values_per_point() const;  // COUNTs added up, padding included
  std::uint64_t packed_step() const;       // point_step without the "_" fields
};

// The largest header looked for: DATA must come within this many bytes.
inline constexpr std::size_t kMaxPcdHeaderBytes = std::size_t{1} << 20;

// Parses the header at the start of `bytes` (the body may be absent). Throws FormatError:
// "not a PCD file: line 1 is '...'", "header line 6: `WIDTH`: expected ...", "DATA bzip2 is not
// supported ...", "empty cloud (0 points)", ...
PcdHeader parse_pcd_header(std::string_view bytes);

// How many bytes of the file the body is to be read from: checks the header against the
// `file_size` (and, for binary_compressed, the two stored sizes in `size_words`, the 8 bytes at
// data_offset, or fewer when the file ends sooner). Throws FormatError when they disagree.
std::uint64_t pcd_bytes_needed(const PcdHeader& header, std::uint64_t file_size,
                               std::string_view size_words);

// The whole file decoded; for the binary encoding the values point into `bytes`, which must
// outlive the result. Throws FormatError.
DecodedCloud decode_pcd(std::string_view bytes);

// LZF (as PCL writes binary_compressed): decompresses all of `in` into exactly `out_size`
// bytes; false with `why` when the stream is malformed or does not fill exactly `out_size`.
bool lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                    std::size_t out_size, std::string* why);

}  // namespace primgrasp::io
