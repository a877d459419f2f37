// PLY (ascii, binary little and big endian): header, element counts, lists, the vertex layout.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    (void)primgrasp::io::ply_min_bytes(bytes);
    (void)primgrasp::io::to_point_cloud(primgrasp::io::decode_ply(bytes));
  } catch (const primgrasp::io::FormatError&) {
  }
  return 0;
}
