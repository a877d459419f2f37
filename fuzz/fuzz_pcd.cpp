// PCD in all three encodings (the DATA line picks one): header, size checks, LZF, ascii rows,
// and the conversion to a PointCloud.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io/pcd.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    (void)primgrasp::io::to_point_cloud(primgrasp::io::decode_pcd(bytes));
  } catch (const primgrasp::io::FormatError&) {
  }
  return 0;
}
