// load_cloud / save_pcd / write_file_atomic on the shipped scenes and on broken files.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "io/input_file.h"
#include "primgrasp/error.h"
#include "primgrasp/io.h"

namespace fs = std::filesystem;
using primgrasp::InputError;
using primgrasp::PointCloud;

namespace {

const fs::path kData = fs::path(PRIMGRASP_SHARED_DATA_DIR) / "scenes";

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("pg_io_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  fs::path operator/(const std::string& name) const { return path_ / name; }
  const fs::path& path() const { return path_; }
  std::size_t count() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(path_), {}));
  }

 private:
  fs::path path_;
};

void write(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}

std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string header(const std::string& fields, const std::string& sizes, const std::string& types,
                   const std::string& counts, int n, const std::string& data) {
  return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types + "\nCOUNT " +
         counts + "\nWIDTH " + std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(n) + "\nDATA " + data + "\n";
}

// Expects load_cloud to throw an InputError with one line that names the file.
std::string expect_input_error(const fs::path& p) {
  try {
    primgrasp::load_cloud(p.string());
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_NE(msg.find("cannot read cloud '" + p.string() + "': "), std::string::npos) << msg;
    return msg;
  }
  ADD_FAILURE() << "no InputError for " << p;
  return {};
}

// A FIFO at `path` holding `bytes` with no writer left: a reader is held open (so that the
// writer need not wait) until this object goes, the bytes are written and the writer closed, so
// that a load reads them all and meets the end.
class FilledFifo {
 public:
  FilledFifo(const fs::path& path, const std::string& bytes) {
    ok_ = ::mkfifo(path.c_str(), 0600) == 0 &&
          (hold_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK)) >= 0;
    const int w = ok_ ? ::open(path.c_str(), O_WRONLY) : -1;
    ok_ = ok_ && w >= 0 &&
          ::write(w, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size());
    if (w >= 0) ::close(w);
  }
  ~FilledFifo() {
    if (hold_ >= 0) ::close(hold_);
  }
  FilledFifo(const FilledFifo&) = delete;
  FilledFifo& operator=(const FilledFifo&) = delete;
  bool ok() const { return ok_; }

 private:
  int hold_ = -1;
  bool ok_ = false;
};

struct SceneExpectation {
  const char* file;
  std::size_t points;
  std::uint32_t width, height;
  bool rgb, labels;
};

}  // namespace

TEST(LoadCloud, EveryShippedSceneLoads) {
  if (!fs::exists(kData)) GTEST_SKIP() << "shared data not found at " << kData;
  // Counts and layout from each file's header (DATA.md).
  const SceneExpectation scenes[] = {
      {"pcl/table_scene_mug_stereo_textured.pcd", 307200, 640, 480, true, false},
      {"pcl/milk_cartoon_all_small_clorox.pcd", 307200, 640, 480, true, false},
      {"pcl/milk_color.pcd", 13704, 13704, 1, true, false},
      {"ros_industrial/table.pcd", 23239, 23239, 1, true, false},
      {"gpd/krylon.pcd", 4467, 4467, 1, true, false},
  };
  for (const SceneExpectation& s : scenes) {
    const fs::path p = kData / s.file;
    if (!fs::exists(p)) GTEST_SKIP() << "missing " << p;
    const PointCloud c = primgrasp::load_cloud(p.string());
    EXPECT_EQ(c.size(), s.points) << s.file;
    EXPECT_EQ(c.width, s.width) << s.file;
    EXPECT_EQ(c.height, s.height) << s.file;
    EXPECT_EQ(c.organized(), s.height > 1) << s.file;
    EXPECT_EQ(c.rgb.size(), s.rgb ? s.points : 0u) << s.file;
    EXPECT_EQ(c.labels.size(), s.labels ? s.points : 0u) << s.file;
    std::size_t finite = 0;
    for (const auto& q : c.points) {
      const bool fin = q.allFinite();
      finite += fin ? 1 : 0;
      // Invalid points are NaN in all three coordinates.
      if (!fin) {
        EXPECT_TRUE(std::isnan(q.x()) && std::isnan(q.y()) && std::isnan(q.z()));
      }
    }
    EXPECT_GT(finite, s.points / 4) << s.file;
    if (s.height == 1) {
      EXPECT_EQ(finite, s.points) << s.file << " is dense";
    }
  }
}

TEST(LoadCloud, MosdScenesHaveLabelFirstAndColour) {
  const fs::path dir = kData / "mosd";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data not found at " << dir;
  int loaded = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".pcd") continue;
    const PointCloud c = primgrasp::load_cloud(e.path().string());
    ++loaded;
    EXPECT_EQ(c.width, 640u);
    EXPECT_EQ(c.height, 480u);
    ASSERT_EQ(c.labels.size(), c.size());
    ASSERT_EQ(c.rgb.size(), c.size());
    // Label 0 marks exactly the invalid points (mOSD README).
    std::size_t mismatched = 0, table = 0, object = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const bool valid = c.points[i].allFinite();
      if (valid != (c.labels[i] != 0)) ++mismatched;
      if (c.labels[i] >= 1 && c.labels[i] <= 9) ++table;
      if (c.labels[i] >= 20) ++object;
    }
    EXPECT_EQ(mismatched, 0u) << e.path();
    EXPECT_GT(table, 10000u) << e.path();
    EXPECT_GT(object, 1000u) << e.path();
  }
  EXPECT_GT(loaded, 0);
}

TEST(LoadCloud, ColourTypesDecodeToTheSameBits) {
  TempDir dir;
  // One point, colour 0x102030 stored as F32 (packed float), U32 and I32.
  const std::uint32_t rgb = 0x102030u;
  float as_float;
  std::memcpy(&as_float, &rgb, 4);
  std::ostringstream f;
  f.precision(10);
  f << as_float;
  write(dir / "f.pcd", header("x y z rgb", "4 4 4 4", "F F F F", "1 1 1 1", 1, "ascii") + "1 2 3 " +
                           f.str() + "\n");
  write(dir / "u.pcd", header("x y z rgba", "4 4 4 4", "F F F U", "1 1 1 1", 1, "ascii") +
                           "1 2 3 " + std::to_string(rgb | 0xFF000000u) + "\n");
  write(dir / "i.pcd", header("x y z rgb", "4 4 4 4", "F F F I", "1 1 1 1", 1, "ascii") + "1 2 3 " +
                           std::to_string(rgb) + "\n");
  for (const char* name : {"f.pcd", "u.pcd", "i.pcd"}) {
    const PointCloud c = primgrasp::load_cloud((dir / name).string());
    ASSERT_EQ(c.rgb.size(), 1u) << name;
    EXPECT_EQ(c.rgb[0], rgb) << name;
    EXPECT_EQ(c.points[0], Eigen::Vector3f(1, 2, 3)) << name;
  }
}

TEST(LoadCloud, NormalsLabelAndNanAreKept) {
  TempDir dir;
  write(dir / "n.pcd", header("label x y z normal_x normal_y normal_z", "4 4 4 4 4 4 4",
                              "U F F F F F F", "1 1 1 1 1 1 1", 2, "ascii") +
                           "7 1 2 3 0 0 1\n0 nan nan nan nan nan nan\n");
  const PointCloud c = primgrasp::load_cloud((dir / "n.pcd").string());
  ASSERT_EQ(c.size(), 2u);
  ASSERT_EQ(c.labels.size(), 2u);
  ASSERT_EQ(c.normals.size(), 2u);
  EXPECT_EQ(c.labels[0], 7u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(c.normals[0], Eigen::Vector3f(0, 0, 1));
  EXPECT_TRUE(std::isnan(c.points[1].x()));
  EXPECT_TRUE(c.rgb.empty());
}

TEST(LoadCloud, MissingFile) {
  TempDir dir;
  const std::string msg = expect_input_error(dir / "nope.pcd");
  EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;
}

TEST(LoadCloud, TruncatedBinary) {
  TempDir dir;
  std::string data(10 * 12, '\0');  // 10 points of 3 floats
  std::string full = header("x y z", "4 4 4", "F F F", "1 1 1", 10, "binary") + data;
  write(dir / "b.pcd", full.substr(0, full.size() - 20));
  expect_input_error(dir / "b.pcd");
}

TEST(LoadCloud, TruncatedAscii) {
  TempDir dir;
  write(dir / "a.pcd",
        header("x y z", "4 4 4", "F F F", "1 1 1", 5, "ascii") + "0 0 0\n1 1 1\n2 2\n");
  expect_input_error(dir / "a.pcd");
}

TEST(LoadCloud, MalformedHeader) {
  TempDir dir;
  write(dir / "h.pcd",
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH banana\nDATA ascii\n");
  expect_input_error(dir / "h.pcd");
  write(dir / "g.pcd", "this is not a point cloud\n");
  expect_input_error(dir / "g.pcd");
}

TEST(LoadCloud, NoXyzField) {
  TempDir dir;
  write(dir / "q.pcd", header("a b c", "4 4 4", "F F F", "1 1 1", 1, "ascii") + "1 2 3\n");
  const std::string msg = expect_input_error(dir / "q.pcd");
  EXPECT_NE(msg.find("x/y/z"), std::string::npos) << msg;
}

TEST(LoadCloud, EmptyCloud) {
  TempDir dir;
  write(dir / "e.pcd", header("x y z", "4 4 4", "F F F", "1 1 1", 0, "ascii"));
  const std::string msg = expect_input_error(dir / "e.pcd");
  EXPECT_NE(msg.find("empty"), std::string::npos) << msg;
}

TEST(LoadCloud, PlyGoodAndBad) {
  TempDir dir;
  write(dir / "good.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
        "end_header\n0 0 1 255 0 0\n1 0 1 0 255 0\n0 1 1 0 0 255\n");
  const PointCloud c = primgrasp::load_cloud((dir / "good.ply").string());
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(1, 0, 1));
  ASSERT_EQ(c.rgb.size(), 3u);
  EXPECT_EQ(c.rgb[0], 0xFF0000u);
  EXPECT_EQ(c.rgb[2], 0x0000FFu);

  write(dir / "bad.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_hea");
  expect_input_error(dir / "bad.ply");
  write(dir / "short.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
        "property float y\nproperty float z\nend_header\n" +
            std::string(24, '\0'));
  expect_input_error(dir / "short.ply");
}

TEST(SavePcd, RoundTripKeepsOrganizedRgbLabel) {
  TempDir dir;
  PointCloud c;
  c.width = 3;
  c.height = 2;
  for (int i = 0; i < 6; ++i) {
    c.points.emplace_back(0.1f * i, -0.2f * i, 1.0f + i);
    c.rgb.push_back(0x010203u * static_cast<std::uint32_t>(i + 1));
    c.labels.push_back(static_cast<std::uint32_t>(10 * i));
  }
  c.points[4].setConstant(std::nanf(""));
  const fs::path p = dir / "out.pcd";
  primgrasp::save_pcd(p.string(), c);
  EXPECT_EQ(dir.count(), 1u) << "no temporary file left";
  EXPECT_NE(read(p).find("DATA binary\n"), std::string::npos);
  const PointCloud d = primgrasp::load_cloud(p.string());
  EXPECT_EQ(d.width, 3u);
  EXPECT_EQ(d.height, 2u);
  ASSERT_EQ(d.size(), 6u);
  ASSERT_EQ(d.rgb.size(), 6u);
  ASSERT_EQ(d.labels.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    if (i == 4) {
      EXPECT_TRUE(std::isnan(d.points[i].x()));
    } else {
      EXPECT_EQ(d.points[i], c.points[i]);
    }
    EXPECT_EQ(d.rgb[i], c.rgb[i]);
    EXPECT_EQ(d.labels[i], c.labels[i]);
  }
}

TEST(SavePcd, PlainXyzHasNoExtraFields) {
  TempDir dir;
  PointCloud c;
  c.points = {{1, 2, 3}, {4, 5, 6}};
  c.width = 2;
  const fs::path p = dir / "xyz.pcd";
  primgrasp::save_pcd(p.string(), c);
  EXPECT_NE(read(p).find("FIELDS x y z\n"), std::string::npos);
  const PointCloud d = primgrasp::load_cloud(p.string());
  EXPECT_TRUE(d.rgb.empty());
  EXPECT_TRUE(d.labels.empty());
  EXPECT_FALSE(d.organized());
}

TEST(WriteFileAtomic, WritesWholeAndReplaces) {
  TempDir dir;
  const fs::path p = dir / "a.json";
  primgrasp::write_file_atomic(p.string(), "first");
  primgrasp::write_file_atomic(p.string(), "second, longer");
  EXPECT_EQ(read(p), "second, longer");
  EXPECT_EQ(dir.count(), 1u);
}

TEST(WriteFileAtomic, FailureLeavesNothing) {
  TempDir dir;
  // Missing directory: no temporary file can be made.
  const fs::path missing = dir / "no_such_dir" / "a.json";
  EXPECT_THROW(primgrasp::write_file_atomic(missing.string(), "x"), primgrasp::OutputError);
  // Target is a directory: refused before anything is written.
  fs::create_directories(dir / "target_dir" / "child");
  try {
    primgrasp::write_file_atomic((dir / "target_dir").string(), "x");
    ADD_FAILURE() << "no OutputError";
  } catch (const primgrasp::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("target_dir': is a directory"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(dir.count(), 1u) << "only target_dir remains";
}

// A FIFO with a writer is read to its end, as the same bytes in a file are; one that no writer
// holds open reads as empty at once (no wait), and is an input error naming it.
TEST(LoadCloud, FifoIsReadToItsEndAndAnEmptyOneIsRefused) {
  TempDir dir;
  const std::string body =
      header("x y z", "4 4 4", "F F F", "1 1 1", 3, "ascii") + "0 0 1\n0.1 0 1\n0 0.1 1\n";
  write(dir / "c.pcd", body);
  const PointCloud from_file = primgrasp::load_cloud((dir / "c.pcd").string());
  const fs::path fifo = dir / "f.pcd";
  PointCloud from_fifo;
  {
    const FilledFifo filled(fifo, body);
    ASSERT_TRUE(filled.ok());
    from_fifo = primgrasp::load_cloud(fifo.string());
  }
  ASSERT_EQ(from_fifo.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(from_fifo.points[i], from_file.points[i]);
  EXPECT_NE(expect_input_error(fifo).find("nothing to read"), std::string::npos);
}

// A FIFO's bytes get the same header checks as a file's, the message telling which it was.
TEST(LoadCloud, PlyCountsBeyondTheBytesAreRefusedFromAFileAndAFifo) {
  TempDir dir;
  const std::string body =
      "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n" +
      std::string(24, '\0');  // a header of 117 bytes, 100 points of 12 bytes needed
  write(dir / "short.ply", body);
  const std::string from_file = expect_input_error(dir / "short.ply");
  EXPECT_NE(from_file.find("': the header's element counts need at least 1317 bytes, the file "
                           "has 141"),
            std::string::npos)
      << from_file;
  const fs::path fifo = dir / "f.ply";
  std::string from_fifo;
  {
    const FilledFifo filled(fifo, body);
    ASSERT_TRUE(filled.ok());
    from_fifo = expect_input_error(fifo);
  }
  EXPECT_NE(from_fifo.find("': the header's element counts need at least 1317 bytes, the pipe "
                           "gave 141"),
            std::string::npos)
      << from_fifo;
}

// The header is read alone first (its first MiB); a binary_compressed body's two sizes that
// start within the last 8 bytes of that MiB, or just after it, are read from the file.
TEST(LoadCloud, CompressedSizesAfterTheFirstMebibyteAreRead) {
  TempDir dir;
  const std::string fields = header("x y z", "4 4 4", "F F F", "1 1 1", 1, "binary_compressed");
  const float xyz[3] = {0.25f, -0.5f, 1.0f};
  std::string data = std::string{'\x0d', 0, 0, 0, '\x0c', 0, 0, 0, '\x0b'};  // 13, 12, run of 12
  data.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  for (const std::size_t offset : {(std::size_t{1} << 20) - 4, std::size_t{1} << 20}) {
    const std::size_t pad = offset - fields.size() - 3;  // "# " and the comment's newline
    write(dir / "c.pcd", "# " + std::string(pad, 'c') + "\n" + fields + data);
    const PointCloud c = primgrasp::load_cloud((dir / "c.pcd").string());
    ASSERT_EQ(c.size(), 1u) << offset;
    EXPECT_EQ(c.points[0], Eigen::Vector3f(0.25f, -0.5f, 1.0f)) << offset;
  }
}

// A pipe is read up to the cap and no further: more is an error, not an allocation.
TEST(ReadDescriptor, PipeBeyondTheCapIsRefused) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  std::thread writer([&] {
    const std::string chunk(5000, 'x');
    (void)!::write(fds[1], chunk.data(), chunk.size());
    ::close(fds[1]);
  });
  std::string bytes, reason;
  EXPECT_FALSE(primgrasp::io::read_descriptor(fds[0], 1000, &bytes, &reason));
  EXPECT_EQ(reason, "more than the 1000 bytes allowed from a pipe");
  EXPECT_LE(bytes.size(), 1001u);
  ::close(fds[0]);
  writer.join();
  ASSERT_EQ(::pipe(fds), 0);
  (void)!::write(fds[1], "abc", 3);
  ::close(fds[1]);
  EXPECT_TRUE(primgrasp::io::read_descriptor(fds[0], 1000, &bytes, &reason));
  EXPECT_EQ(bytes, "abc");
  ::close(fds[0]);
}
