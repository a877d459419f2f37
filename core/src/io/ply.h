// Internal: the PLY reader (ascii, binary_little_endian, binary_big_endian), on bytes.
//
// Every element of the file is read in order (lists included, so that the file is checked whole),
// and the `vertex` element becomes the cloud: x y z (required), nx ny nz (or normal_x/y/z),
// red green blue as uchar (packed into rgb), label. The element counts are checked against the
// bytes that follow the header before anything is allocated.
#pragma once

#include <string_view>

#include "io/cloud_fields.h"

namespace primgrasp::io {

inline constexpr std::size_t kMaxPlyHeaderBytes = std::size_t{1} << 20;

// The least number of bytes of the file the body needs, from the header alone (the caller
// checks it against the file's size before reading the file). Throws FormatError.
std::uint64_t ply_min_bytes(std::string_view header_bytes);

// Throws FormatError: "not a PLY file ...", "header line 3: ...", "ascii data line 12: ...",
// "binary data: ...".
DecodedCloud decode_ply(std::string_view bytes);

}  // namespace primgrasp::io
