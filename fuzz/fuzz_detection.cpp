// A detection JSON as `intent` and `summary` read it.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "output/read_detection.h"
#include "primgrasp/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)primgrasp::detection_from_text(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
  } catch (const primgrasp::InputError&) {
  }
  return 0;
}
