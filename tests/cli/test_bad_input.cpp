// The bad-input matrix (docs/reliability.md): hostile files, configs, scenes, detections,
// trajectories and output paths, each built here in a few lines, each run through the CLI as a
// user would -- under a memory limit, so that a regression fails instead of eating the machine.
// Each must give its documented exit code and one line on stderr naming what and where, print
// nothing on stdout, and leave no output file behind.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace fs = std::filesystem;

namespace {

using primgrasp::cli_support::RunResult;
using primgrasp::cli_support::slurp;

// Address space for one CLI run: the Release CLI runs in 0.1 GB (a detection of the mug frame in
// 0.2 GB); the failures this guards against reached 2-4 GB. Sanitizer builds
// reserve terabytes of shadow memory up front, so there ASan's own RSS limit stands in. The
// timeout only stops a run that hangs: an instrumented run of the 300,000-row trajectory below
// took over 120 s on the shared 2-core machine under load (3.8 s in Release).
#ifdef PRIMGRASP_SANITIZE
const std::string kLimit = "ASAN_OPTIONS=\"${ASAN_OPTIONS}:hard_rss_limit_mb=1500\" timeout 900 ";
#else
const std::string kLimit = "ulimit -v 500000; timeout 60 ";
#endif

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

std::string le32(std::uint32_t v) {
  return std::string{static_cast<char>(v & 0xff), static_cast<char>((v >> 8) & 0xff),
                     static_cast<char>((v >> 16) & 0xff), static_cast<char>(v >> 24)};
}

std::string pcd(const std::string& dims, const std::string& data,
                const std::string& fields = "x y z", const std::string& sizes = "4 4 4",
                const std::string& types = "F F F") {
  return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types + "\n" + dims +
         "\nDATA " + data + "\n";
}

std::string pcd_n(std::uint64_t n, const std::string& data) {
  return pcd("WIDTH " + std::to_string(n) + "\nHEIGHT 1\nPOINTS " + std::to_string(n), data);
}

std::string ply(std::uint64_t vertices, const std::string& format) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
}

// A detection with one grasp whose pose is `pose` (rows), for summary and intent.
std::string detection(const std::string& pose) {
  const std::string I = "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]";
  return R"({"schema_version":"1.0","input":{"path":"x","points":1,"organized":false,"width":1,)"
         R"("height":1},"frame":{"source":"camera_axes","camera_to_base":)" +
         I +
         R"(},"support_plane":null,"objects":[{"id":0,"num_points":9,"centroid":[0,0,0],)"
         R"("delta":0.5,"primitive":{"type":"sphere","params":{"radius":[0.03]},"rmse":0},)"
         R"("grasps":[{"kind":"top","label":"top","g_p":[0,0,0],"g1":[1,0,0],"g2":[0,1,0],)"
         R"("pose":)" +
         pose + "}]}]}";
}

// An alias bomb: nine levels of nine aliases (9^9 values once expanded) in a few hundred bytes.
std::string alias_bomb(const std::string& key) {
  std::string y = key + ": [&a0 [x, x, x, x, x, x, x, x, x]";
  for (int i = 1; i <= 9; ++i) {
    const std::string p = "*a" + std::to_string(i - 1);
    y += ",\n  &a" + std::to_string(i) + " [" + p;
    for (int k = 1; k < 9; ++k) y += ", " + p;
    y += "]";
  }
  return y + "]\n";
}

// A Unix socket bound at `path` (left in place when the descriptor is closed).
void bind_socket(const fs::path& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  ASSERT_LT(path.string().size(), sizeof addr.sun_path) << path;
  std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  EXPECT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0) << path;
  ::close(fd);
}

class Dir {
 public:
  explicit Dir(const std::string& name)
      : path_(fs::path(PRIMGRASP_BINARY_DIR) / "tests" / "bad_input_tmp" / name) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  fs::path file(const std::string& name, const std::string& content) const {
    std::ofstream(path_ / name, std::ios::binary) << content;
    return path_ / name;
  }
  fs::path operator/(const std::string& name) const { return path_ / name; }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct Case {
  std::string name;
  int code;
  std::string pattern;                          // a regular expression the stderr line matches
  std::function<std::string(const Dir&)> args;  // builds the inputs, returns the arguments
};

const std::string kScene = std::string(PRIMGRASP_SOURCE_DIR) + "/hosts/cli/demo/scene.yaml";
const std::string kMug =
    std::string(PRIMGRASP_SHARED_DATA_DIR) + "/scenes/pcl/table_scene_mug_stereo_textured.pcd";

// detect on a file `name` with `content`, --output out.json (which must not appear).
std::function<std::string(const Dir&)> detect(const std::string& name, const std::string& content) {
  return [=](const Dir& d) {
    return "detect " + q(d.file(name, content)) + " --output " + q(d / "out.json");
  };
}

std::function<std::string(const Dir&)> detect_with_config(const std::string& yaml) {
  return [=](const Dir& d) {
    return "detect " + q(d.file("in.pcd", pcd_n(1, "ascii") + "0 0 1\n")) + " --config " +
           q(d.file("c.yaml", yaml)) + " --output " + q(d / "out.json");
  };
}

std::function<std::string(const Dir&)> check(const std::string& yaml) {
  return [=](const Dir& d) { return "config check " + q(d.file("c.yaml", yaml)); };
}

std::function<std::string(const Dir&)> synth(const std::string& yaml) {
  return [=](const Dir& d) {
    return "synth " + q(d.file("s.yaml", yaml)) + " --output " + q(d / "out.pcd");
  };
}

std::function<std::string(const Dir&)> intent(const std::string& detection_json,
                                              const std::string& trajectory,
                                              const std::string& extra = "") {
  return [=](const Dir& d) {
    return "intent " + q(d.file("d.json", detection_json)) + " " + q(d.file("t.csv", trajectory)) +
           " --output " + q(d / "out.json") + extra;
  };
}

const std::string kRigid = "[[1,0,0,0],[0,1,0,0],[0,0,1,0.2],[0,0,0,1]]";
const std::string kTrajectory = "0,0,0,0.5,0,0,0,1\n1,0,0,0.3,0,0,0,1\n";

std::vector<Case> cases() {
  std::vector<Case> c;
  // ---- point clouds: lying headers cost nothing; malformed bodies are refused -------------
  c.push_back({"CompressedSizeBelowWhatThePointsNeed", 3,
               "uncompressed size 12 differs from the 1200000 bytes",
               detect("c.pcd", pcd_n(100000, "binary_compressed") + le32(13) + le32(12) +
                                   std::string(1, '\x0b') + std::string(12, 'a'))});
  c.push_back({"CompressedSizeHalfWhatThePointsNeed", 3, "uncompressed size 600000 differs",
               detect("c.pcd", pcd_n(100000, "binary_compressed") + le32(13) + le32(600000) +
                                   std::string(1, '\x0b') + std::string(12, 'a'))});
  c.push_back({"CompressedSizeBeyondWhatLzfCanExpandTo", 3,
               "13 compressed bytes cannot expand to 1200000",
               detect("c.pcd", pcd_n(100000, "binary_compressed") + le32(13) + le32(1200000) +
                                   std::string(1, '\x0b') + std::string(12, 'a'))});
  c.push_back({"UncompressedSizeOfOneBillion", 3,
               "uncompressed size 1000000000 differs from the 12 bytes",
               detect("c.pcd", pcd_n(1, "binary_compressed") + le32(13) + le32(1000000000) +
                                   std::string(13, '\0'))});
  c.push_back({"CompressedStreamLongerThanNeeded", 3,
               "decompresses to more than the 12 bytes expected",
               detect("c.pcd", pcd_n(1, "binary_compressed") + le32(14) + le32(12) +
                                   std::string(1, '\x0c') + std::string(13, 'a'))});
  c.push_back({"CompressedBackReferenceBeforeTheStart", 3, "back-reference points before the start",
               detect("c.pcd", pcd_n(1, "binary_compressed") + le32(2) + le32(12) + "\x20\x05")});
  c.push_back({"TwoHundredMillionPointsIn161Bytes", 3,
               "binary data of 0 bytes is shorter than the 2400000000",
               detect("p.pcd", pcd_n(200000000, "binary"))});
  c.push_back({"OneBillionAsciiPoints", 3,
               "ascii data of 6 bytes cannot hold the header's 1000000000 points",
               detect("p.pcd", pcd_n(1000000000, "ascii") + "0 0 1\n")});
  c.push_back({"WidthMinusOne", 3,
               "header line 5: `WIDTH`: expected an integer from 0 to 4294967295, got '-1'",
               detect("w.pcd", pcd("WIDTH -1\nHEIGHT 1", "ascii") + "0 0 1\n")});
  c.push_back({"CountOfOneBillion", 3,
               "`COUNT`: expected a count from 1 to 1048576, got '1000000000'",
               detect("k.pcd",
                      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1000000000\nWIDTH 1\n"
                      "DATA binary\n")});
  c.push_back({"DataBzip2", 3,
               "DATA 'bzip2' is not supported \\(expected ascii, binary or binary_compressed\\)",
               detect("z.pcd", pcd_n(1, "bzip2") + "BZh91AY&SY")});
  c.push_back({"AsciiRowsNotNumbers", 3, "ascii data line 9: `x`: expected a number, got 'abc'",
               detect("a.pcd", pcd_n(1, "ascii") + "abc def ghi\n")});
  c.push_back({"AsciiRowWithTooFewColumns", 3,
               "ascii data line 10: expected 3 values \\(x y z\\), got 2",
               detect("a.pcd", pcd_n(2, "ascii") + "0 0 1\n0 100\n")});
  c.push_back({"AsciiRowWithTooManyColumns", 3,
               "ascii data line 9: expected 3 values \\(x y z\\), got 4",
               detect("a.pcd", pcd_n(1, "ascii") + "0 0 1 5\n")});
  c.push_back({"AsciiMoreRowsThanPoints", 3,
               "ascii data line 10: more rows than the header's 1 point\\n",
               detect("a.pcd", pcd_n(1, "ascii") + "0 0 1\n0 0 2\n")});
  c.push_back({"TextFile", 3, "not a PCD file: line 1 is 'just some text'",
               detect("t.pcd", "just some text\nand more\n")});
  c.push_back({"RandomBytes", 3, "not a PCD file: line 1 is '\\?\\?",
               detect("r.pcd", std::string("\x89\xfe\x01\x02\x7f\x10\x80\x90", 8))});
  c.push_back({"PlyTwoHundredMillionVertices", 3,
               "the header's element counts need at least 2400000123 bytes, the file has 147",
               detect("v.ply", ply(200000000, "binary_little_endian") + std::string(24, '\0'))});
  c.push_back({"PlyVertexCountMaximum", 3,
               "element counts need at least 25769803878 bytes, the file has 115",
               detect("v.ply", ply(4294967295u, "ascii") + "0 0 1\n")});
  c.push_back({"PlyNegativeVertexCount", 3,
               "expected `element NAME COUNT` with a count from 0 to 4294967295, got '-5'",
               detect("v.ply",
                      "ply\nformat ascii 1.0\nelement vertex -5\nproperty float x\nend_header\n")});
  c.push_back({"PlyAsciiGarbageRows", 3, "ascii data line 9: `vertex.x`: 'foo' is not a number",
               detect("v.ply", ply(2, "ascii") + "0 0 1\nfoo bar baz\n")});
  c.push_back({"DevZeroAsInput", 3,
               "cannot read cloud '/dev/zero': not a regular file \\(a character device\\)",
               [](const Dir& d) { return "detect /dev/zero --output " + q(d / "out.json"); }});
  c.push_back(
      {"ViewpointOriginNotZero", 3,
       "header line 7: `VIEWPOINT`: the sensor origin 0.5 0 0 is not 0 0 0",
       detect("c.pcd",
              pcd("WIDTH 1\nHEIGHT 1\nVIEWPOINT 0.5 0 0 1 0 0 0\nPOINTS 1", "ascii") + "0 0 1\n")});
  c.push_back({"FifoWithoutWriterAsInput", 3,
               "nothing to read \\(the pipe's writer sent no bytes\\)", [](const Dir& d) {
                 ::mkfifo((d / "f.pcd").c_str(), 0600);
                 return "detect " + q(d / "f.pcd") + " --output " + q(d / "out.json");
               }});
  c.push_back({"SparseGigabyteAsInput", 3, "not a PCD file: line 1 is", [](const Dir& d) {
                 const fs::path p = d.file("big.pcd", "");
                 fs::resize_file(p, std::uintmax_t{1} << 30);
                 return "detect " + q(p) + " --output " + q(d / "out.json");
               }});
  // A directory is a batch of its clouds (docs/cli.md): one without any is an input error.
  c.push_back(
      {"DirectoryAsInput", 3, "input error: directory '.*' holds no .pcd or .ply file",
       [](const Dir& d) { return "-q detect " + q(d.path()) + " --output " + q(d.path()); }});
  // ---- configs and scenes ------------------------------------------------------------------
  c.push_back(
      {"DirectoryAsConfig", 2, "config error: cannot read `.*`: is a directory", [](const Dir& d) {
         return "detect " + q(d.file("in.pcd", pcd_n(1, "ascii") + "0 0 1\n")) + " --config " +
                q(d.path());
       }});
  c.push_back({"DevZeroAsConfig", 2, "cannot read `/dev/zero`: not a regular file",
               [](const Dir&) { return std::string("config check /dev/zero"); }});
  c.push_back({"SparseGigabyteConfig", 2, "is 1073741824 bytes, more than the 16777216 allowed",
               [](const Dir& d) {
                 const fs::path p = d.file("big.yaml", "");
                 fs::resize_file(p, std::uintmax_t{1} << 30);
                 return "config check " + q(p);
               }});
  c.push_back({"FifoAsConfig", 2, "cannot read `.*c.yaml`: not a regular file \\(a FIFO\\)",
               [](const Dir& d) {
                 ::mkfifo((d / "c.yaml").c_str(), 0600);
                 return "config check " + q(d / "c.yaml");
               }});
  c.push_back({"DevZeroAsScene", 2, "cannot read `/dev/zero`: not a regular file",
               [](const Dir& d) { return "synth /dev/zero --output " + q(d / "out.pcd"); }});
  c.push_back({"FifoAsScene", 2, "not a regular file \\(a FIFO\\)", [](const Dir& d) {
                 ::mkfifo((d / "s.yaml").c_str(), 0600);
                 return "synth " + q(d / "s.yaml") + " --output " + q(d / "out.pcd");
               }});
  c.push_back({"AliasBombConfig", 2, "expands to more than 1000000 values",
               check(alias_bomb("selection"))});
  c.push_back(
      {"AliasBombScene", 2, "expands to more than 1000000 values", synth(alias_bomb("objects"))});
  c.push_back({"RobotOf40000Characters", 2,
               "`robot`: a value of 40000 characters, more than the 4096 allowed",
               check("robot: " + std::string(40000, 'a') + "\n")});
  c.push_back({"RobotOf1000Characters", 2,
               "`robot`: expected a string of at most 64 characters, got one of 1000",
               check("robot: " + std::string(1000, 'a') + "\n")});
  c.push_back({"PrimitiveOf40000Digits", 2, "`primitives\\[1\\]`: a value of 40000 characters",
               check("primitives: [sphere, " + std::string(40000, '1') + "]\n")});
  c.push_back({"PrimitiveOf2000Characters", 2,
               "`primitives\\[0\\]`: expected a string of at most 64 characters",
               check("primitives: [" + std::string(2000, 'b') + "]\n")});
  // valijson's uniqueItems reported each of the 8 million equal pairs: 9 s and 1.7 GB.
  c.push_back({"PrimitivesOf4000EmptyItems", 2,
               "`primitives`: expected a list of 1 to 32 names, got a list of 4000 items",
               check("primitives: [sphere" + std::string(4000, ',') + "]\n")});
  c.push_back({"ConfigValueNotUtf8", 2, "`robot`: a value that is not valid UTF-8, at .*c.yaml:1",
               check("robot: par\x90llel\n")});
  c.push_back({"SceneValueNotUtf8", 2,
               "`sensor.fy`: a value that is not valid UTF-8, at .*s.yaml:1",
               synth("sensor: {width: 32, height: 24, fy: 26\x90"
                     "2.5}\n")});
  c.push_back({"ConfigKeyNotUtf8", 2, "`selection`: a key that is not valid UTF-8",
               check("selection: {\xc0\xaf: 1}\n")});
  c.push_back({"NestedTooDeep", 2, "nested more than 64 levels deep",
               check("selection: " + std::string(100, '[') + std::string(100, ']') + "\n")});
  c.push_back({"MultiDocumentYaml", 2,
               "expected one YAML document, got more \\(the second at .*c.yaml:3\\)",
               check("threads: 1\n---\nthreads: 2\n")});
  // yaml-cpp reports an endless run of empty documents after a line starting with a comma.
  c.push_back({"YamlLineStartingWithAComma", 2, "expected one YAML document, got more",
               check(",eucompare: {}robot: robotiq_2f85\n\n")});
  c.push_back({"SceneLineStartingWithAComma", 2, "expected one YAML document, got more",
               synth("   primitives: [ellipsoid, cylinder, box]\n   ellipsoid:\n, 0.1]\n   ")});
  c.push_back({"PluginConfigErrorInDetect", 2, "config error: `sphere.ransac.max_iterations`",
               detect_with_config("sphere: {ransac: {max_iterations: 2000000000}}\n")});
  c.push_back({"PluginConfigErrorInConfigCheck", 2, "config error: `sphere.ransac.max_iterations`",
               check("sphere: {ransac: {max_iterations: 2000000000}}\n")});
  c.push_back({"OverlappingBandsInConfigCheck", 2, "config error: bands of .* overlap",
               check("sphere: {band: [0, 0.5]}\n")});
  c.push_back({"OverlappingBandsInDetect", 2, "config error: bands of .* overlap",
               detect_with_config("sphere: {band: [0, 0.5]}\n")});
  c.push_back({"IntentConfigInConfigCheck", 2, "config error: `distance_orientation`: unknown key",
               check("distance_orientation: {distance_weight: 0, orientation_weight: 0}\n")});
  c.push_back({"IntentScorerConfigError", 2,
               "config error: `distance_orientation.orientation_weight`", [](const Dir& d) {
                 const fs::path cfg =
                     d.file("i.yaml",
                            "distance_orientation: {distance_weight: 0, orientation_weight: 0}\n");
                 return intent(detection(kRigid), kTrajectory,
                               " --scorer distance_orientation --config " + q(cfg))(d);
               }});
  c.push_back({"SynthResolutionTooLarge", 2,
               "`sensor.width`: expected an integer >= 1 and <= 4096, got 8192",
               synth("sensor: {width: 8192, height: 8192}\n")});
  c.push_back(
      {"SceneIntegerBeyondInt64", 2,
       "`sensor.height`: expected an integer .*, got 1.1111111111111111e\\+21, at .*s.yaml:1",
       synth("sensor: {width: 13, height: 1111111111111111111112}\n")});
  c.push_back({"MeshFileIsDevZero", 3, "cannot open /dev/zero: not a regular file",
               synth("objects: [{type: mesh, file: /dev/zero, position: [0, 0]}]\n")});
  c.push_back({"SparseGigabyteMesh", 3, "is 1073741824 bytes, more than the 268435456 allowed",
               [](const Dir& d) {
                 fs::resize_file(d.file("big.obj", ""), std::uintmax_t{1} << 30);
                 return synth("objects: [{type: mesh, file: big.obj, position: [0, 0]}]\n")(d);
               }});
  c.push_back(
      {"FifoAsMesh", 3, "cannot open .*m.obj: not a regular file \\(a FIFO\\)", [](const Dir& d) {
         ::mkfifo((d / "m.obj").c_str(), 0600);
         return synth("objects: [{type: mesh, file: m.obj, position: [0, 0]}]\n")(d);
       }});
  // ---- detections and trajectories -----------------------------------------------------------
  c.push_back({"SummaryOfEmptyObject", 3,
               "detection '.*': `schema_version`: expected a value \\(required key\\)",
               [](const Dir& d) { return "summary " + q(d.file("d.json", "{}")); }});
  c.push_back({"SummaryOfAMillionBrackets", 3, "nested more than 32 levels deep", [](const Dir& d) {
                 return "summary " + q(d.file("d.json", std::string(1000000, '[')));
               }});
  c.push_back({"IntentOnAMillionBrackets", 3, "nested more than 32 levels deep",
               intent(std::string(1000000, '['), kTrajectory)});
  c.push_back(
      {"TrajectoryLineNested100000Deep", 3, "line 2: not a flat JSON object",
       intent(detection(kRigid), "0,0,0,0.5,0,0,0,1\n{\"t\": " + std::string(100000, '[') + "\n")});
  c.push_back({"NonRigidGraspPose", 3,
               "`objects\\[0\\].grasps\\[0\\].pose`: expected a rigid transform",
               intent(detection("[[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]"), kTrajectory)});
  c.push_back({"RejectedSampleLeavesNoOutput", 3, "line 2: sample rejected: time goes backwards",
               intent(detection(kRigid), "1,0,0,0.5,0,0,0,1\n0,0,0,0.3,0,0,0,1\n")});
  c.push_back({"DevZeroAsDetection", 3, "cannot read detection '/dev/zero': not a regular file",
               [](const Dir& d) {
                 return "intent /dev/zero " + q(d.file("t.csv", kTrajectory)) + " --output " +
                        q(d / "out.json");
               }});
  c.push_back({"SparseGigabyteDetection", 3, "is 1073741824 bytes, more than the 67108864 allowed",
               [](const Dir& d) {
                 fs::resize_file(d.file("big.json", ""), std::uintmax_t{1} << 30);
                 return "summary " + q(d / "big.json");
               }});
  c.push_back({"DevZeroAsTrajectory", 3,
               "cannot read trajectory '/dev/zero': not a regular file \\(a character device\\)",
               [](const Dir& d) {
                 return "intent " + q(d.file("d.json", detection(kRigid))) +
                        " /dev/zero --output " + q(d / "out.json");
               }});
  c.push_back(
      {"SparseGigabyteTrajectory", 3, "line 1: longer than 1048576 bytes", [](const Dir& d) {
         fs::resize_file(d.file("t.csv", ""), std::uintmax_t{1} << 30);
         return "intent " + q(d.file("d.json", detection(kRigid))) + " " + q(d / "t.csv") +
                " --output " + q(d / "out.json");
       }});
  c.push_back({"FifoAsTrajectory", 3,
               "cannot read trajectory '.*': not a regular file \\(a FIFO\\)", [](const Dir& d) {
                 ::mkfifo((d / "t.csv").c_str(), 0600);
                 return "intent " + q(d.file("d.json", detection(kRigid))) + " " + q(d / "t.csv") +
                        " --output " + q(d / "out.json");
               }});
  c.push_back({"DirectoryAsTrajectory", 3, "cannot read trajectory '.*t.csv': is a directory",
               [](const Dir& d) {
                 fs::create_directories(d / "t.csv");
                 return "intent " + q(d.file("d.json", detection(kRigid))) + " " + q(d / "t.csv") +
                        " --output " + q(d / "out.json");
               }});
  c.push_back(
      {"MissingTrajectory", 3, "cannot read trajectory '.*t.csv': no such file", [](const Dir& d) {
         return "intent " + q(d.file("d.json", detection(kRigid))) + " " + q(d / "t.csv") +
                " --output " + q(d / "out.json");
       }});
  // ---- outputs -------------------------------------------------------------------------------
  c.push_back({"OutputIntoMissingDirectory", 1,
               "output error: cannot write '.*': no such directory", [](const Dir& d) {
                 return "detect " + q(kMug) + " --output " + q(d / "missing" / "out.json");
               }});
  c.push_back({"OutputOntoDirectory", 1, "output error: cannot write '.*': is a directory",
               [](const Dir& d) {
                 fs::create_directories(d / "out.json");
                 return "detect " + q(kMug) + " --output " + q(d / "out.json");
               }});
  c.push_back({"OutputToFifoWithoutReader", 1, "a FIFO that no process reads", [](const Dir& d) {
                 ::mkfifo((d / "out.json").c_str(), 0600);
                 return "detect " + q(kMug) + " --output " + q(d / "out.json");
               }});
  c.push_back({"OutputOntoSocket", 1, "output error: cannot write '.*s.json': is a socket",
               [](const Dir& d) {
                 bind_socket(d / "s.json");
                 return "detect " + q(kMug) + " --output " + q(d / "s.json");
               }});
  c.push_back({"StdoutOnFullDevice", 1,
               "output error: cannot write to stdout: No space left on device",
               [](const Dir&) { return "config default >/dev/full"; }});
  c.push_back({"SynthTruthIntoMissingDirectory", 1,
               "cannot write '.*missing/t.json': no such directory", [](const Dir& d) {
                 return "synth " + q(kScene) + " --output " + q(d / "out.pcd") + " --truth " +
                        q(d / "missing" / "t.json");
               }});
  return c;
}

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, ExitCodeOneLineAndNoOutput) {
  const Case& c = GetParam();
  const Dir dir(c.name);
  const std::string args = c.args(dir);
  if (args.find(kMug) != std::string::npos && !fs::exists(kMug)) GTEST_SKIP() << "missing " << kMug;
  const RunResult r = primgrasp::cli_support::run_shell(
      kLimit + "'" + std::string(PRIMGRASP_CLI) + "' " + args, dir.path());
  EXPECT_EQ(r.code, c.code) << args << "\nstderr: " << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(c.pattern))) << "stderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr: " << r.err;
  EXPECT_TRUE(r.out.empty() || args.find(">/dev/full") != std::string::npos) << r.out;
  for (const char* out : {"out.json", "out.pcd"}) {
    const fs::path p = dir / out;
    EXPECT_TRUE(!fs::exists(p) || fs::is_directory(p) || fs::is_fifo(p)) << p << " was written";
  }
  for (const auto& e : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().filename().string().rfind(".out", 0), std::string::npos)
        << "temporary file left: " << e.path();
  }
  if (!HasFailure()) fs::remove_all(dir.path());
}

INSTANTIATE_TEST_SUITE_P(Matrix, BadInput, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& p) { return p.param.name; });

// ---- what hostile-looking inputs must still do -------------------------------------------------

class Accepted : public ::testing::Test {
 protected:
  Accepted() : dir_(::testing::UnitTest::GetInstance()->current_test_info()->name()) {}
  RunResult run(const std::string& args) const {
    return primgrasp::cli_support::run_shell(
        kLimit + "'" + std::string(PRIMGRASP_CLI) + "' " + args, dir_.path());
  }
  std::string one_point() const { return q(dir_.file("in.pcd", pcd_n(1, "ascii") + "0 0 1\n")); }
  Dir dir_;
};

// 300,000 samples (13 MB): the steps are streamed, so memory does not grow with them (the run
// kept every step, about 2 KB each, before).
TEST_F(Accepted, LongTrajectoryStreamsInBoundedMemory) {
  std::string rows;
  for (int i = 0; i < 300000; ++i) rows += std::to_string(i) + ",0,0,0.5,0,0,0,1\n";
  const fs::path d = dir_.file("d.json", detection(kRigid)), t = dir_.file("t.csv", rows);
  const RunResult quiet = run("intent " + q(d) + " " + q(t) + " --quiet");
  EXPECT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.out.rfind("selected: object 0 grasp 0", 0), 0u) << quiet.out.substr(0, 200);
  const RunResult full =
      run("intent " + q(d) + " " + q(t) + " --quiet --output " + q(dir_ / "o.json"));
  ASSERT_EQ(full.code, 0) << full.err;
  const std::string json = slurp(dir_ / "o.json");
  EXPECT_EQ(json.substr(json.size() - 2), "}\n");
  EXPECT_GT(json.size(), 300000u * 60);
}

// A quaternion of 1e200 is the same rotation as its unit quaternion (its squared norm, 1e400,
// overflowed to inf, and the normalised quaternion became zeros).
TEST_F(Accepted, HugeQuaternionIsNormalisedWithoutOverflow) {
  const fs::path d = dir_.file("d.json", detection(kRigid));
  const fs::path unit = dir_.file("u.csv", "0,0,0,0.5,0,0,1,1\n1,0.1,0,0.4,0,0,0,1\n");
  const fs::path huge = dir_.file("h.csv", "0,0,0,0.5,0,0,1e200,1e200\n1,0.1,0,0.4,0,0,0,1e200\n");
  const RunResult a = run("intent " + q(d) + " " + q(unit) + " --output " + q(dir_ / "a.json"));
  const RunResult b = run("intent " + q(d) + " " + q(huge) + " --output " + q(dir_ / "b.json"));
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(slurp(dir_ / "a.json"), slurp(dir_ / "b.json"));
  EXPECT_NE(slurp(dir_ / "a.json").find("\"dR_deg\""), std::string::npos);
}

TEST_F(Accepted, ExistingFileKeepsItsMode) {
  const fs::path out = dir_.file("out.json", "old");
  fs::permissions(out, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  const RunResult r = run("detect " + one_point() + " --output " + q(out));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(fs::status(out).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_NE(slurp(out).find("\"schema_version\""), std::string::npos);
}

TEST_F(Accepted, FileNameOf245Characters) {
  const fs::path out = dir_ / (std::string(240, 'n') + ".json");
  const RunResult r = run("detect " + one_point() + " --output " + q(out));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_.path()), {}), 4) << "in.pcd, out, captures";
}

// A file name is bytes: one that is not UTF-8 is detected, its path written with U+FFFD in
// the detection (the JSON library threw on it, after the detection, with exit 1).
TEST_F(Accepted, CloudPathThatIsNotUtf8) {
  const fs::path in = dir_.file("in\x90.pcd", pcd_n(1, "ascii") + "0 0 1\n");
  const RunResult r = run("detect " + q(in) + " --output " + q(dir_ / "out.json"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(dir_ / "out.json").find("in\xef\xbf\xbd.pcd"), std::string::npos);
}

TEST_F(Accepted, SymbolicLinkStaysALink) {
  const fs::path target = dir_.file("target.json", "old"), link = dir_ / "link.json";
  fs::create_symlink(target, link);
  const RunResult r = run("detect " + one_point() + " --output " + q(link));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_NE(slurp(target).find("\"schema_version\""), std::string::npos);
}

TEST_F(Accepted, FifoWithAReaderIsWrittenDirectly) {
  const fs::path fifo = dir_ / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const RunResult r = run("detect " + one_point() + " --output " + q(fifo) + " & cat " + q(fifo) +
                          " > " + q(dir_ / "got.json") + "; wait $!");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_NE(slurp(dir_ / "got.json").find("\"schema_version\""), std::string::npos);
}

// Copies of /dev/null and /dev/full (as root: mknod) stay character devices: written directly,
// never renamed over. The full one fails with the device's error and exit 1.
TEST_F(Accepted, CharacterDevicesAreWrittenDirectly) {
  const fs::path null_copy = dir_ / "null", full_copy = dir_ / "full";
  if (::mknod(null_copy.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0 ||
      ::mknod(full_copy.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0) {
    GTEST_SKIP() << "mknod needs root";
  }
  const RunResult ok = run("detect " + one_point() + " --output " + q(null_copy));
  EXPECT_EQ(ok.code, 0) << ok.err;
  const RunResult full = run("detect " + one_point() + " --output " + q(full_copy));
  EXPECT_EQ(full.code, 1);
  EXPECT_NE(full.err.find("output error: cannot write '" + full_copy.string() +
                          "': No space left on device"),
            std::string::npos)
      << full.err;
  EXPECT_TRUE(fs::is_character_file(null_copy));
  EXPECT_TRUE(fs::is_character_file(full_copy));
}

}  // namespace
