// load_cloud (the PCD and PLY readers of this folder, on the bytes of a checked file), the PCD
// writer, and the outputs written whole or not at all (primgrasp/io.h).
#include "primgrasp/io.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <functional>

#include "io/input_file.h"
#include "io/pcd.h"
#include "io/ply.h"
#include "primgrasp/error.h"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw InputError("cannot read cloud '" + path + "': " + reason);
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Reads `n` bytes at `offset` of a cloud's source into `out` (replacing it); throws FormatError.
using ReadBytes = std::function<void(std::uint64_t offset, std::size_t n, std::string* out)>;

// How many of a source's `available` bytes the body is to be read from, the cloud's header at
// the start of `head` checked against them: a PLY's element counts (the message ends with
// `source`, e.g. "the file has", and the count), a PCD's points (pcd_bytes_needed, the first
// data words, a binary_compressed body's sizes, taken from `head`, or from `read_more` when
// `head` stops before them). Throws FormatError.
std::uint64_t body_end(const std::string& head, std::uint64_t available, bool ply,
                       const std::string& source, const ReadBytes& read_more) {
  if (ply) {
    const std::uint64_t need = io::ply_min_bytes(head);
    if (need > available) {
      throw io::FormatError("the header's element counts need at least " + std::to_string(need) +
                            " bytes, " + source + " " + std::to_string(available));
    }
    return available;
  }
  const io::PcdHeader h = io::parse_pcd_header(head);
  std::string words = head.substr(std::min(head.size(), h.data_offset), 8);
  if (words.size() < 8 && h.data_offset + words.size() < available && read_more) {
    read_more(h.data_offset,
              static_cast<std::size_t>(std::min<std::uint64_t>(8, available - h.data_offset)),
              &words);
  }
  return io::pcd_bytes_needed(h, available, words);
}

// The header alone first, so that a file whose header is not a cloud's, or whose counts the
// file cannot hold, is refused before its body is read.
std::string read_checked(io::InputFile& file, bool ply) {
  const auto read = [&file](std::uint64_t offset, std::size_t n, std::string* out) {
    if (!file.read(offset, n, out)) throw io::FormatError(file.reason());
  };
  const std::size_t header_limit = ply ? io::kMaxPlyHeaderBytes : io::kMaxPcdHeaderBytes;
  std::string bytes;
  read(0, static_cast<std::size_t>(std::min<std::uint64_t>(file.size(), header_limit)), &bytes);
  const std::uint64_t end = body_end(bytes, file.size(), ply, "the file has", read);
  if (end > bytes.size()) read(0, static_cast<std::size_t>(end), &bytes);
  bytes.resize(static_cast<std::size_t>(end));
  return bytes;
}

// A pipe's bytes, all read: the header's counts checked against them as a file's are against
// its size, the bytes cut to what the body needs.
void check_stream(std::string& bytes, bool ply) {
  if (bytes.empty()) throw io::FormatError("nothing to read (the pipe's writer sent no bytes)");
  bytes.resize(static_cast<std::size_t>(body_end(bytes, bytes.size(), ply, "the pipe gave", {})));
}

PointCloud decode(const std::string& bytes, bool ply) {
  return io::to_point_cloud(ply ? io::decode_ply(bytes) : io::decode_pcd(bytes));
}

// `detect -` and pipes: PLY when the bytes start with its magic line, else PCD.
bool starts_as_ply(const std::string& bytes) {
  return bytes.compare(0, 4, "ply\n") == 0 || bytes.compare(0, 5, "ply\r\n") == 0;
}

}  // namespace

PointCloud load_cloud(const std::string& path) {
  std::string bytes, reason;
  try {
    if (path == "-") {
      if (!io::read_descriptor(0, io::kMaxStreamCloudBytes, &bytes, &reason)) {
        fail(path, "standard input: " + reason);
      }
      const bool ply = starts_as_ply(bytes);
      check_stream(bytes, ply);
      return decode(bytes, ply);
    }
    io::InputFile file;
    if (!file.open(path, true)) fail(path, file.reason());
    if (file.fifo()) {
      if (!file.read_stream(io::kMaxStreamCloudBytes, &bytes)) fail(path, file.reason());
      const bool ply = starts_as_ply(bytes);
      check_stream(bytes, ply);
      return decode(bytes, ply);
    }
    const bool ply = lower_extension(path) == ".ply";
    bytes = read_checked(file, ply);
    return decode(bytes, ply);
  } catch (const io::FormatError& e) {
    fail(path, e.what());
  }
}

std::string encode_pcd(const PointCloud& cloud) {
  const std::size_t n = cloud.size();
  const bool organized =
      cloud.organized() && static_cast<std::size_t>(cloud.width) * cloud.height == n;
  const bool has_rgb = cloud.rgb.size() == n && n > 0;
  const bool has_label = cloud.labels.size() == n && n > 0;
  std::string fields = "x y z", types = "F F F";
  if (has_rgb) fields += " rgb", types += " F";  // PCL's packed float: the bits of 0x00RRGGBB
  if (has_label) fields += " label", types += " U";
  const std::size_t count = 3 + (has_rgb ? 1 : 0) + (has_label ? 1 : 0);
  std::string sizes = "4", ones = "1";
  for (std::size_t i = 1; i < count; ++i) sizes += " 4", ones += " 1";
  const std::size_t width = organized ? cloud.width : n;
  const std::size_t height = organized ? cloud.height : 1;
  std::string out = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields +
                    "\nSIZE " + sizes + "\nTYPE " + types + "\nCOUNT " + ones + "\nWIDTH " +
                    std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
                    "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) + "\nDATA binary\n";
  const std::size_t header = out.size();
  out.resize(header + n * count * 4);
  char* p = out.data() + header;
  for (std::size_t i = 0; i < n; ++i) {
    std::memcpy(p, cloud.points[i].data(), 12);
    p += 12;
    if (has_rgb) {
      const std::uint32_t c = cloud.rgb[i] & 0xFFFFFFu;
      std::memcpy(p, &c, 4);
      p += 4;
    }
    if (has_label) {
      std::memcpy(p, &cloud.labels[i], 4);
      p += 4;
    }
  }
  return out;
}

void save_pcd(const std::string& path, const PointCloud& cloud) {
  write_file_atomic(path, encode_pcd(cloud));
}

}  // namespace primgrasp
