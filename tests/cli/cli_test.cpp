// End-to-end tests of the `primgrasp` command: exit codes, one-line errors, no partial output,
// schema-valid JSON on real and synthetic scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "primgrasp/plugin.h"
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "cli_runner.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using primgrasp::cli_support::RunResult;
using primgrasp::cli_support::slurp;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(PRIMGRASP_BINARY_DIR) / "tests" / "cli_tmp" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // Runs the CLI with `args` (shell words), capturing stdout and stderr.
  RunResult run(const std::string& args) const {
    return primgrasp::cli_support::run_cli(PRIMGRASP_CLI, dir_, args);
  }

  fs::path write(const std::string& name, const std::string& content) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }

  static std::string data(const std::string& rel) {
    return std::string(PRIMGRASP_SHARED_DATA_DIR) + "/" + rel;
  }

  // Asserts a failed run: the exit code, exactly one line on stderr naming `needle`, no output.
  void expect_failure(const RunResult& r, int code, const std::string& needle,
                      const fs::path& output = {}) const {
    EXPECT_EQ(r.code, code) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    if (!output.empty()) {
      EXPECT_FALSE(fs::exists(output)) << output;
    }
    // Nothing else left behind: no temporary files in the output directory.
    if (!output.empty()) {
      for (const auto& e : fs::directory_iterator(output.parent_path())) {
        const std::string n = e.path().filename().string();
        EXPECT_TRUE(n == "stdout.txt" || n == "stderr.txt" || n.rfind("in_", 0) == 0) << n;
      }
    }
  }

  fs::path dir_;
};

void expect_schema_valid(const json& doc) {
  const json schema_doc =
      json::parse(slurp(fs::path(PRIMGRASP_SOURCE_DIR) / "schemas" / "detection.schema.json"));
  valijson::Schema schema;
  valijson::SchemaParser parser;
  valijson::adapters::NlohmannJsonAdapter schema_adapter(schema_doc);
  parser.populateSchema(schema_adapter, schema);
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter doc_adapter(doc);
  const bool ok = validator.validate(schema, doc_adapter, &results);
  std::string errors;
  valijson::ValidationResults::Error e;
  while (results.popError(e)) {
    for (const std::string& c : e.context) errors += c;
    errors += ": " + e.description + "\n";
  }
  EXPECT_TRUE(ok) << errors;
}

}  // namespace

TEST_F(CliTest, HelpAndUsageErrors) {
  EXPECT_EQ(run("--help").code, 0);
  const RunResult none = run("");
  EXPECT_EQ(none.code, 2);
  const RunResult bad = run("detect");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("input"), std::string::npos) << bad.err;
  // A usage error points at the help of the subcommand it is about.
  EXPECT_NE(bad.err.find("(see primgrasp detect --help)"), std::string::npos) << bad.err;
  const RunResult nested = run("eval scenes");
  EXPECT_EQ(nested.code, 2);
  EXPECT_NE(nested.err.find("(see primgrasp eval scenes --help)"), std::string::npos) << nested.err;
  const RunResult top = run("frobnicate");
  EXPECT_EQ(top.code, 2);
  EXPECT_NE(top.err.find("(see primgrasp --help)"), std::string::npos) << top.err;
}

TEST_F(CliTest, EvalScenesHelpPromisesNoSvg) {
  const RunResult r = run("eval scenes --help");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("scenes.json and scenes.csv"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("SVG"), std::string::npos) << r.out;
}

TEST_F(CliTest, ConfigCheckNamesTheGripperFile) {
  const fs::path cfg = write("franka.yaml", "robot: franka_hand\n");
  const RunResult r = run("config check '" + cfg.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("robot franka_hand (gripper file "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("adapter parallel_gripper)"), std::string::npos) << r.out;
}

TEST_F(CliTest, MissingInputFile) {
  const fs::path out = dir_ / "out.json";
  const RunResult r =
      run("detect '" + (dir_ / "nope.pcd").string() + "' --output '" + out.string() + "'");
  expect_failure(r, 3, "nope.pcd", out);
}

TEST_F(CliTest, TruncatedAndMalformedPcd) {
  const std::string header =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      "WIDTH 100\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 100\nDATA binary\n";
  const fs::path truncated = write("in_truncated.pcd", header + std::string(37, '\0'));
  const fs::path out = dir_ / "out.json";
  expect_failure(run("detect '" + truncated.string() + "' --output '" + out.string() + "'"), 3,
                 "in_truncated.pcd", out);
  const fs::path garbage = write("in_garbage.pcd", "this is not a point cloud\n");
  expect_failure(run("detect '" + garbage.string() + "' --output '" + out.string() + "'"), 3,
                 "in_garbage.pcd", out);
  const fs::path ply =
      write("in_bad.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n");
  expect_failure(run("detect '" + ply.string() + "' --output '" + out.string() + "'"), 3,
                 "in_bad.ply", out);
}

TEST_F(CliTest, EmptyAllNanAndInfiniteClouds) {
  const std::string head =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
      "COUNT 1 1 1\n";
  const fs::path out = dir_ / "out.json";
  const fs::path empty = write(
      "in_empty.pcd", head + "WIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n");
  expect_failure(run("detect '" + empty.string() + "' --output '" + out.string() + "'"), 3,
                 "in_empty.pcd", out);
  const fs::path nan =
      write("in_nan.pcd", head +
                              "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA "
                              "ascii\nnan nan nan\nnan nan nan\nnan nan nan\n");
  expect_failure(run("detect '" + nan.string() + "' --output '" + out.string() + "'"), 3, "finite",
                 out);
  const fs::path inf = write("in_inf.pcd", head +
                                               "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
                                               "3\nDATA ascii\n0 0 1\ninf 0 1\n0 1 1\n");
  expect_failure(run("detect '" + inf.string() + "' --output '" + out.string() + "'"), 3,
                 "infinite", out);
}

TEST_F(CliTest, ConfigErrors) {
  const fs::path out = dir_ / "out.json";
  const std::string in = data("scenes/gpd/krylon.pcd");
  const fs::path syntax = write("in_syntax.yaml", "clustering:\n  tolerance: [0.02\n");
  expect_failure(
      run("detect '" + in + "' --config '" + syntax.string() + "' --output '" + out.string() + "'"),
      2, "in_syntax.yaml:", out);
  const fs::path schema = write("in_schema.yaml", "clustering:\n  tolerance: -1\n");
  const RunResult r =
      run("detect '" + in + "' --config '" + schema.string() + "' --output '" + out.string() + "'");
  expect_failure(r, 2, "`clustering.tolerance`", out);
  EXPECT_NE(r.err.find("in_schema.yaml:2"), std::string::npos) << r.err;
  const fs::path unknown = write("in_unknown.yaml", "clustering:\n  tolerence: 0.02\n");
  expect_failure(run("config check '" + unknown.string() + "'"), 2, "tolerence");
  EXPECT_EQ(run("config check '" + unknown.string() + "'").code, 2);
}

// A rule between two keys is the plugin factory's to check; its ConfigError outlives the
// plugin's shared object, which is unloaded while the error propagates.
TEST_F(CliTest, ARuleBetweenPluginKeysIsAConfigError) {
  const fs::path out = dir_ / "out.json";
  const fs::path cfg = write("in_radii.yaml", "sphere:\n  radius_min: 0.3\n");
  expect_failure(run("detect '" + data("scenes/gpd/krylon.pcd") + "' --config '" + cfg.string() +
                     "' --output '" + out.string() + "'"),
                 2, "`sphere.radius_max`", out);
}

TEST_F(CliTest, UnknownPlugin) {
  const fs::path out = dir_ / "out.json";
  const fs::path cfg = write("in_plugin.yaml", "primitives: [sphere, teapot]\n");
  expect_failure(run("detect '" + data("scenes/gpd/krylon.pcd") + "' --config '" + cfg.string() +
                     "' --output '" + out.string() + "'"),
                 4, "teapot", out);
}

TEST_F(CliTest, RequiredSupportPlaneMissing) {
  const fs::path in = data("scenes/gpd/krylon.pcd");
  if (!fs::exists(in)) GTEST_SKIP() << "shared data missing: " << in;
  const fs::path out = dir_ / "out.json";
  const fs::path cfg = write("in_required.yaml", "support_plane:\n  requirement: required\n");
  expect_failure(run("detect '" + in.string() + "' --config '" + cfg.string() + "' --output '" +
                     out.string() + "'"),
                 3, "support plane", out);
}

TEST_F(CliTest, DefaultConfigRoundTrips) {
  const RunResult r = run("config default");
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path cfg = write("default.yaml", r.out);
  const RunResult check = run("config check '" + cfg.string() + "'");
  EXPECT_EQ(check.code, 0) << check.err;
}

TEST_F(CliTest, PluginsListsShippedPlugins) {
  const RunResult r = run("plugins");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"sphere", "cylinder", "box", "parallel_gripper"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name << " missing from:\n" << r.out;
  }
  // Each grasp strategy with the primitive types it serves, at the end of its line.
  for (const char* type : {"sphere", "cylinder", "box"}) {
    const std::string name = std::string(type) + "_paper";
    const std::size_t line = r.out.find(name + " ");  // NAME column, of the strategy's row
    ASSERT_NE(line, std::string::npos) << name << " missing from:\n" << r.out;
    EXPECT_EQ(r.out.rfind("\ngrasp_strategy ", line), r.out.rfind('\n', line)) << r.out;
    const std::string rest = r.out.substr(line, r.out.find('\n', line) - line);
    EXPECT_NE(rest.find(std::string("serves: ") + type), std::string::npos) << rest;
  }
}

TEST_F(CliTest, MugSceneIsSchemaValidWithOneMug) {
  const fs::path in = data("scenes/pcl/table_scene_mug_stereo_textured.pcd");
  if (!fs::exists(in)) GTEST_SKIP() << "shared data missing: " << in;
  const fs::path out = dir_ / "mug.json";
  const RunResult r = run("detect '" + in.string() + "' --indices --output '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  const json doc = json::parse(slurp(out));
  expect_schema_valid(doc);
  EXPECT_EQ(doc["frame"]["source"], "support_plane");
  ASSERT_FALSE(doc["support_plane"].is_null());
  // The mug is one object: exactly one cluster of mug size (the scene's mug, handle included,
  // is ~15.9k points, 135 x 81 x 101 mm; the only other cluster is a 238-point fragment), with
  // its centroid at about half the mug's height above the table (z = 0 in this frame).
  ASSERT_FALSE(doc["objects"].empty());
  int mugs = 0;
  for (const json& o : doc["objects"]) {
    EXPECT_EQ(o["indices"].size(), o["num_points"].get<std::size_t>());
    if (o["num_points"].get<int>() < 5000) continue;
    ++mugs;
    const double z = o["centroid"][2].get<double>();
    EXPECT_GT(z, 0.03);
    EXPECT_LT(z, 0.08);
  }
  EXPECT_EQ(mugs, 1);
}

TEST_F(CliTest, StdoutWithoutOutputFlag) {
  const fs::path in = data("scenes/gpd/krylon.pcd");
  if (!fs::exists(in)) GTEST_SKIP() << "shared data missing: " << in;
  const RunResult r = run("detect '" + in.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const json doc = json::parse(r.out);
  expect_schema_valid(doc);
  EXPECT_EQ(doc["frame"]["source"], "camera_axes");
  EXPECT_TRUE(doc["support_plane"].is_null());
  ASSERT_EQ(doc["objects"].size(), 1u);
  EXPECT_FALSE(doc["objects"][0].contains("indices"));
}

TEST_F(CliTest, SynthThenDetectDemoScene) {
  const fs::path pcd = dir_ / "demo.pcd";
  const RunResult s = run("synth '" + std::string(PRIMGRASP_SOURCE_DIR) +
                          "/hosts/cli/demo/scene.yaml' --output '" + pcd.string() + "'");
  ASSERT_EQ(s.code, 0) << s.err;
  ASSERT_TRUE(fs::exists(pcd));
  ASSERT_TRUE(fs::exists(dir_ / "demo.truth.json"));
  const fs::path out = dir_ / "demo.json";
  const RunResult d = run("detect '" + pcd.string() + "' --output '" + out.string() + "'");
  ASSERT_EQ(d.code, 0) << d.err;
  const json doc = json::parse(slurp(out));
  expect_schema_valid(doc);
  const json truth = json::parse(slurp(dir_ / "demo.truth.json"));
  EXPECT_EQ(doc["objects"].size(), truth["objects"].size());
  const RunResult sum = run("summary '" + out.string() + "'");
  EXPECT_EQ(sum.code, 0) << sum.err;
  EXPECT_NE(sum.out.find("object 0"), std::string::npos) << sum.out;
}

// -v writes the detector's info lines to stderr (stdout keeps the JSON alone), no flag writes
// nothing, -q silences the commands' own progress lines; PCL never prints.
TEST_F(CliTest, VerboseAndQuietLogging) {
  const fs::path scene = write("two.yaml",
                               "seed: 5\nsensor: {width: 320, height: 240, fx: 262.5, fy: 262.5, "
                               "cx: 159.5, cy: 119.5, noise: kinect}\n"
                               "table: {size: [1.0, 0.8], center: [0, 0]}\nobjects:\n"
                               "  - {type: sphere, radius: 0.04, position: [-0.1, 0.0]}\n"
                               "  - {type: cylinder, radius: 0.035, height: 0.12, position: "
                               "[0.1, 0.0]}\n");
  const fs::path pcd = dir_ / "two.pcd";
  const RunResult quiet = run("-q synth '" + scene.string() + "' --output '" + pcd.string() + "'");
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;
  const RunResult plain = run("detect '" + pcd.string() + "'");
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_TRUE(plain.err.empty()) << plain.err;
  const RunResult verbose = run("detect '" + pcd.string() + "' --verbose");
  ASSERT_EQ(verbose.code, 0) << verbose.err;
  EXPECT_EQ(json::parse(verbose.out)["objects"].size(), 2u);
  for (const char* needle : {"primgrasp: [info] detect ", " inliers", "clusters, 2 objects",
                             "primgrasp: [info] object 0: ", "primgrasp: [info] object 1: ",
                             "primgrasp: [info] timing: "}) {
    EXPECT_NE(verbose.err.find(needle), std::string::npos) << needle << " in:\n" << verbose.err;
  }
  EXPECT_EQ(verbose.err.find("[pcl::"), std::string::npos) << verbose.err;
  EXPECT_EQ(run("-v -q detect '" + pcd.string() + "'").code, 2);
}

// A small frame of a ball and a can (320x240) for the output tests; returns the PCD.
fs::path small_scene(const fs::path& dir) {
  const fs::path scene = dir / "small.yaml";
  std::ofstream(scene)
      << "seed: 6\nsensor: {width: 320, height: 240, fx: 262.5, fy: 262.5, "
         "cx: 159.5, cy: 119.5, noise: kinect}\n"
         "table: {size: [1.0, 0.8], center: [0, 0]}\nobjects:\n"
         "  - {type: sphere, radius: 0.04, position: [-0.1, 0.0]}\n"
         "  - {type: cylinder, radius: 0.03, height: 0.12, position: [0.1, 0.0]}\n";
  return scene;
}

// `detect -`, /dev/stdin fed by a pipe and a FIFO with a writer read the cloud as the file gives
// it: the same detection but for input.path (and the timings); PLY is told by its first line.
TEST_F(CliTest, CloudFromStandardInputPipesAndFifos) {
  const fs::path pcd = dir_ / "small.pcd";
  ASSERT_EQ(
      run("-q synth '" + small_scene(dir_).string() + "' --output '" + pcd.string() + "'").code, 0);
  const auto same_as = [](json doc, const std::string& path) {
    doc.erase("timing_ms");
    doc["input"]["path"] = path;
    return doc;
  };
  const RunResult file = run("detect '" + pcd.string() + "'");
  ASSERT_EQ(file.code, 0) << file.err;
  const json want = json::parse(file.out);
  ASSERT_GE(want["objects"].size(), 2u);
  const std::string cli = "'" + std::string(PRIMGRASP_CLI) + "'";
  const fs::path fifo = dir_ / "cloud.fifo";
  fs::remove(fifo);
  ASSERT_EQ(std::system(("mkfifo '" + fifo.string() + "'").c_str()), 0);
  for (const auto& [command, path] : std::vector<std::pair<std::string, std::string>>{
           {"cat '" + pcd.string() + "' | " + cli + " detect -", "-"},
           {"cat '" + pcd.string() + "' | " + cli + " detect /dev/stdin", "/dev/stdin"},
           {"cat '" + pcd.string() + "' > '" + fifo.string() + "' & " + cli + " detect '" +
                fifo.string() + "'; wait",
            fifo.string()}}) {
    const RunResult r = primgrasp::cli_support::run_shell(command, dir_);
    ASSERT_EQ(r.code, 0) << command << ": " << r.err;
    const json got = json::parse(r.out);
    EXPECT_EQ(got["input"]["path"], path);
    EXPECT_EQ(same_as(got, ""), same_as(want, "")) << command;
  }
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n0 0 1\n0.1 0 1\n0 0.1 1\n";
  const RunResult p =
      primgrasp::cli_support::run_shell("printf '" + ply + "' | " + cli + " detect -", dir_);
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_EQ(json::parse(p.out)["input"]["points"], 3);
  const RunResult empty = primgrasp::cli_support::run_shell(cli + " detect - < /dev/null", dir_);
  EXPECT_EQ(empty.code, 3);
  EXPECT_NE(empty.err.find("cannot read cloud '-': nothing to read"), std::string::npos)
      << empty.err;
}

// A can wider than Omega gets Table III's pinch only: the detection says which groups are missing
// and why (schema-valid), and summary prints them under the object.
TEST_F(CliTest, MissingGraspGroupsSayWhyInTheJsonAndTheSummary) {
  const fs::path pcd = dir_ / "small.pcd";
  ASSERT_EQ(
      run("-q synth '" + small_scene(dir_).string() + "' --output '" + pcd.string() + "'").code, 0);
  const fs::path narrow = write("narrow.yaml", "parallel_gripper: {max_opening: 0.05}\n");
  const fs::path out = dir_ / "narrow.json";
  const RunResult r = run("detect '" + pcd.string() + "' --config '" + narrow.string() +
                          "' --output '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const json doc = json::parse(slurp(out));
  expect_schema_valid(doc);
  const json* can = nullptr;
  for (const json& o : doc["objects"]) {
    if (o["primitive"].is_object() && o["primitive"]["type"] == "cylinder") can = &o;
  }
  ASSERT_NE(can, nullptr) << doc.dump();
  ASSERT_EQ((*can)["missing_grasps"].size(), 2u);
  EXPECT_EQ((*can)["missing_grasps"][0]["label"], "side");
  EXPECT_EQ((*can)["missing_grasps"][0]["reason"], "wider_than_gripper");
  EXPECT_NE((*can)["missing_grasps"][0]["message"].get<std::string>().find("Omega 0.050 m"),
            std::string::npos);
  EXPECT_FALSE(can->contains("parameters"));  // typed parameters live in the primitive
  EXPECT_EQ((*can)["primitive"]["parameters"]["radius"]["unit"], "m");
  EXPECT_FALSE((*can)["primitive"]["parameters"].contains("protrusion_points"));  // no --indices
  const RunResult sum = run("summary '" + out.string() + "'");
  ASSERT_EQ(sum.code, 0) << sum.err;
  EXPECT_NE(sum.out.find("    no side: wider_than_gripper (diameter "), std::string::npos)
      << sum.out;
  EXPECT_NE(sum.out.find("    no top: wider_than_gripper"), std::string::npos) << sum.out;
}

// The output names what made it: version, robot adapter (Omega, tool frame), the plugins with
// versions, the config's digest; --embed-config writes the effective config, which loads back
// to the same digest.
TEST_F(CliTest, DetectionIsSelfDescribing) {
  const fs::path pcd = dir_ / "small.pcd";
  ASSERT_EQ(
      run("-q synth '" + small_scene(dir_).string() + "' --output '" + pcd.string() + "'").code, 0);
  const fs::path franka = write("franka.yaml", "robot: franka_hand\n");
  const RunResult r =
      run("detect '" + pcd.string() + "' --config '" + franka.string() + "' --embed-config");
  ASSERT_EQ(r.code, 0) << r.err;
  const json doc = json::parse(r.out);
  expect_schema_valid(doc);
  EXPECT_EQ(doc["schema_version"], "1.4");
  std::string version = run("--version").out;
  version.erase(version.find_last_not_of("\n") + 1);
  EXPECT_EQ(doc["generator"]["version"], version);
  const json& robot = doc["robot"];
  EXPECT_EQ(robot["name"], "franka_hand");
  EXPECT_EQ(robot["adapter"], "parallel_gripper");
  EXPECT_NEAR(robot["max_opening"].get<double>(), 0.08, 1e-12);  // the gripper file's value
  EXPECT_EQ(robot["tool_frame"]["approach"], "+z");              // its tool_frame
  EXPECT_EQ(robot["tool_frame"]["closing"], "+y");
  std::vector<std::string> names;
  for (const json& p : doc["plugins"]) {
    names.push_back(p["name"]);
    EXPECT_FALSE(p["version"].get<std::string>().empty()) << p;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"sphere", "cylinder", "box", "box_paper",
                                             "cylinder_paper", "sphere_paper",
                                             "parallel_gripper"}));
  EXPECT_EQ(doc["config"]["source"], franka.string());
  ASSERT_TRUE(doc["config"].contains("effective"));

  // The embedded config is a config file: it checks, and it gives the same digest.
  const fs::path effective = write("effective.yaml", doc["config"]["effective"].dump(1));
  EXPECT_EQ(run("config check '" + effective.string() + "'").code, 0);
  const RunResult again =
      run("detect '" + pcd.string() + "' --config '" + effective.string() + "'");
  ASSERT_EQ(again.code, 0) << again.err;
  const json doc2 = json::parse(again.out);
  EXPECT_EQ(doc2["config"]["digest"], doc["config"]["digest"]);
  EXPECT_FALSE(doc2["config"].contains("effective"));
  const RunResult defaults = run("detect '" + pcd.string() + "'");
  EXPECT_NE(json::parse(defaults.out)["config"]["digest"], doc["config"]["digest"]);
  EXPECT_EQ(json::parse(defaults.out)["robot"]["name"], "parallel_gripper");
}

// Every pose is also position + orientation (xyzw, w >= 0), the same transform as the rows.
TEST_F(CliTest, PosesAlsoAsPositionAndQuaternion) {
  const fs::path pcd = dir_ / "small.pcd";
  ASSERT_EQ(
      run("-q synth '" + small_scene(dir_).string() + "' --output '" + pcd.string() + "'").code, 0);
  const RunResult r = run("detect '" + pcd.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const json doc = json::parse(r.out);
  auto check = [](const json& owner, const std::string& name) {
    const json& m = owner[name];
    const json& p = owner[name + "_position"];
    const json& q = owner[name + "_orientation"];
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    EXPECT_NEAR(x * x + y * y + z * z + w * w, 1.0, 1e-12) << name;
    EXPECT_GE(w, 0.0) << name;
    // The rotation matrix of (x, y, z, w), row by row.
    const double rot[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                              {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                              {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
    for (int i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(p[i].get<double>(), m[i][3].get<double>()) << name;
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(rot[i][k], m[i][k].get<double>(), 1e-9) << name;
    }
  };
  check(doc["frame"], "camera_to_base");
  std::size_t grasps = 0;
  for (const json& o : doc["objects"]) {
    for (const json& g : o["grasps"]) {
      check(g, "pose");
      check(g, "pre_grasp");
      ++grasps;
    }
  }
  EXPECT_GT(grasps, 0u);
}

// summary and intent read schema 1.0 (no provenance, poses as rows only) and 1.1; another
// version is an input error naming both.
TEST_F(CliTest, SummaryAndIntentReadVersionsOneZeroAndOneOne) {
  const fs::path pcd = dir_ / "small.pcd";
  ASSERT_EQ(
      run("-q synth '" + small_scene(dir_).string() + "' --output '" + pcd.string() + "'").code, 0);
  const fs::path now = dir_ / "now.json";
  ASSERT_EQ(run("detect '" + pcd.string() + "' --output '" + now.string() + "'").code, 0);
  json old = json::parse(slurp(now));
  old["schema_version"] = "1.0";
  for (const char* key : {"generator", "robot", "plugins", "config"}) old.erase(key);
  old["frame"].erase("camera_to_base_position");
  old["frame"].erase("camera_to_base_orientation");
  for (json& o : old["objects"]) {
    for (json& g : o["grasps"]) {
      for (const char* key :
           {"pose_position", "pose_orientation", "pre_grasp_position", "pre_grasp_orientation"}) {
        g.erase(key);
      }
    }
  }
  const fs::path then = write("then.json", old.dump());
  const fs::path traj = write("traj.csv", "t,x,y,z,qx,qy,qz,qw\n0,0,0.4,0.5,0,0,0,1\n");
  for (const fs::path& f : {now, then}) {
    const RunResult sum = run("summary '" + f.string() + "'");
    EXPECT_EQ(sum.code, 0) << f << ": " << sum.err;
    EXPECT_NE(sum.out.find("object 0"), std::string::npos) << sum.out;
    EXPECT_EQ(sum.out.find("robot parallel_gripper") != std::string::npos, f == now) << sum.out;
    const RunResult intent = run("intent '" + f.string() + "' '" + traj.string() + "' --quiet");
    EXPECT_EQ(intent.code, 0) << f << ": " << intent.err;
  }
  old["schema_version"] = "2.0";
  const fs::path future = write("future.json", old.dump());
  const RunResult r = run("intent '" + future.string() + "' '" + traj.string() + "'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("\"1.0\" or \"1.1\""), std::string::npos) << r.err;
}

TEST_F(CliTest, PluginWithWrongAbiOrNoEntryPointIsRefused) {
  const fs::path in = data("scenes/gpd/krylon.pcd");
  if (!fs::exists(in)) GTEST_SKIP() << "shared data missing: " << in;
  const fs::path out = dir_ / "out.json";
  const fs::path abi = write(
      "in_abi.yaml", std::string("plugin_paths: ['") + PG_BAD_PLUGIN_DIR + "']\nrobot: bad_abi\n");
  const RunResult r = run("detect '" + in.string() + "' --config '" + abi.string() +
                          "' --output '" + out.string() + "'");
  expect_failure(r, 4, "pg_robot_bad_abi.so", out);
  EXPECT_NE(r.err.find("999"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expects " + std::to_string(primgrasp::kPluginAbiVersion)),
            std::string::npos)
      << r.err;
  const fs::path entry = write("in_entry.yaml", std::string("plugin_paths: ['") +
                                                    PG_BAD_PLUGIN_DIR + "']\nrobot: no_entry\n");
  const RunResult e = run("detect '" + in.string() + "' --config '" + entry.string() +
                          "' --output '" + out.string() + "'");
  expect_failure(e, 4, "primgrasp_plugin_descriptor", out);
  // `primgrasp plugins` lists the broken files as refused, and the good ones still.
  const RunResult list = run("plugins --config '" + abi.string() + "'");
  EXPECT_NE(list.code, 0);  // the config itself names a broken robot
  const fs::path paths_only =
      write("in_paths.yaml", std::string("plugin_paths: ['") + PG_BAD_PLUGIN_DIR + "']\n");
  const RunResult l2 = run("plugins --config '" + paths_only.string() + "'");
  EXPECT_EQ(l2.code, 0) << l2.err;
  EXPECT_NE(l2.out.find("refused"), std::string::npos) << l2.out;
  EXPECT_NE(l2.out.find("parallel_gripper"), std::string::npos) << l2.out;
}

// Switching the robot is a config change only. A 10 cm can (c_r = 5 cm) is narrower than the
// MICO's opening (Omega = 13.6 cm) and wider than the Franka Hand's (8 cm): Side/Top with the
// first, Pinch with the second (Table III).
TEST_F(CliTest, RobotSwitchChangesSideTopToPinch) {
  const fs::path scene =
      write("can.yaml",
            "seed: 3\nsensor: {noise: kinect}\ntable: {size: [1.0, 0.8], center: [0, 0]}\n"
            "objects:\n  - {type: cylinder, radius: 0.05, height: 0.12, position: [0.0, 0.0]}\n");
  const fs::path pcd = dir_ / "can.pcd";
  ASSERT_EQ(run("synth '" + scene.string() + "' --output '" + pcd.string() + "'").code, 0);
  // The grasp kinds (the labels also say on which side, e.g. of a protrusion).
  auto kinds_with = [&](const std::string& robot) {
    const fs::path cfg = write(robot + ".yaml", "robot: " + robot + "\n");
    const fs::path out = dir_ / (robot + ".json");
    const RunResult r = run("detect '" + pcd.string() + "' --config '" + cfg.string() +
                            "' --output '" + out.string() + "'");
    EXPECT_EQ(r.code, 0) << r.err;
    const json doc = json::parse(slurp(out));
    std::vector<std::string> kinds;
    EXPECT_EQ(doc["objects"].size(), 1u);
    if (doc["objects"].size() != 1 || doc["objects"][0]["primitive"].is_null()) return kinds;
    EXPECT_EQ(doc["objects"][0]["primitive"]["type"], "cylinder");
    for (const json& g : doc["objects"][0]["grasps"]) kinds.push_back(g["kind"]);
    std::sort(kinds.begin(), kinds.end());
    return kinds;
  };
  EXPECT_EQ(kinds_with("mico"), (std::vector<std::string>{"side", "top"}));
  EXPECT_EQ(kinds_with("franka_hand"), (std::vector<std::string>{"pinch"}));
}

// ---- several inputs: one detector, one DIR/STEM.json per input ------------------------------

class CliBatchTest : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    for (const char* rel : {"scenes/gpd/krylon.pcd", "scenes/pcl/milk_color.pcd"}) {
      if (!fs::exists(data(rel))) GTEST_SKIP() << "shared data missing: " << data(rel);
    }
    fs::create_directories(dir_ / "in");
    fs::create_directories(dir_ / "out");
    fs::copy_file(data("scenes/gpd/krylon.pcd"), dir_ / "in" / "a.pcd");
    fs::copy_file(data("scenes/pcl/milk_color.pcd"), dir_ / "in" / "b.pcd");
  }

  // The detection of one input alone (stdout), without its timings.
  json single(const fs::path& input) const {
    const RunResult r = run("detect '" + input.string() + "'");
    EXPECT_EQ(r.code, 0) << r.err;
    return without_timing(json::parse(r.out));
  }

  static json without_timing(json doc) {
    doc.erase("timing_ms");
    return doc;
  }

  std::vector<std::string> outputs() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_ / "out")) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  std::string in(const char* name) const { return "'" + (dir_ / "in" / name).string() + "'"; }
  std::string out_dir() const { return " --output '" + (dir_ / "out").string() + "'"; }
};

// Each output is the input's own detection, as `detect` on it alone writes it; stderr has one
// time line per frame and the batch's median.
TEST_F(CliBatchTest, FilesGoToOneJsonEachAsDetectedAlone) {
  const RunResult r = run("detect " + in("a.pcd") + " " + in("b.pcd") + out_dir());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  ASSERT_EQ(outputs(), (std::vector<std::string>{"a.json", "b.json"}));
  for (const char* stem : {"a", "b"}) {
    const json doc = json::parse(slurp(dir_ / "out" / (std::string(stem) + ".json")));
    expect_schema_valid(doc);
    EXPECT_TRUE(doc["timing_ms"]["total"].is_number());
    EXPECT_EQ(without_timing(doc), single(dir_ / "in" / (std::string(stem) + ".pcd"))) << stem;
  }
  EXPECT_NE(r.err.find("a.pcd -> "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("b.pcd -> "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 inputs, 2 written, 0 failed; median per frame: load "), std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 3) << r.err;
}

// A directory stands for its .pcd and .ply files (by name, other files left alone); a list
// names one input per line, on standard input with `--list -`.
TEST_F(CliBatchTest, DirectoryAndListOnStandardInput) {
  write("in/notes.txt", "not a cloud\n");
  RunResult r = run("-q detect '" + (dir_ / "in").string() + "'" + out_dir());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(outputs(), (std::vector<std::string>{"a.json", "b.json"}));

  fs::remove_all(dir_ / "out");
  fs::create_directories(dir_ / "out");
  const fs::path list = write("list.txt", "# inputs\n" + (dir_ / "in" / "b.pcd").string() + "\n\n" +
                                              (dir_ / "in" / "a.pcd").string() + "\r\n");
  r = primgrasp::cli_support::run_shell("'" + std::string(PRIMGRASP_CLI) + "' detect --list -" +
                                            out_dir() + " < '" + list.string() + "'",
                                        dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(outputs(), (std::vector<std::string>{"a.json", "b.json"}));
  EXPECT_LT(r.err.find("b.pcd -> "), r.err.find("a.pcd -> ")) << "list order: " << r.err;
}

// A failing input gets its one-line error and no file; the others are still written; the exit
// code is the first failure's (3: input).
TEST_F(CliBatchTest, AFailingInputLeavesNoOutputAndTheRestIsWritten) {
  write("in/trunc.pcd", slurp(dir_ / "in" / "a.pcd").substr(0, 600));
  const RunResult r = run("-q detect " + in("missing.pcd") + " " + in("a.pcd") + " " +
                          in("trunc.pcd") + " " + in("b.pcd") + out_dir());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(outputs(), (std::vector<std::string>{"a.json", "b.json"}));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
  EXPECT_NE(r.err.find("primgrasp: input error: cannot read cloud '" +
                       (dir_ / "in" / "missing.pcd").string()),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("trunc.pcd"), std::string::npos) << r.err;

  // An output that cannot be written (a directory in the way): exit 1, the next input written.
  fs::remove_all(dir_ / "out");
  fs::create_directories(dir_ / "out" / "a.json");
  const RunResult w = run("-q detect " + in("a.pcd") + " " + in("b.pcd") + out_dir());
  EXPECT_EQ(w.code, 1) << w.err;
  EXPECT_NE(w.err.find("primgrasp: output error: "), std::string::npos) << w.err;
  EXPECT_TRUE(fs::is_directory(dir_ / "out" / "a.json"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / "b.json"));
}

// Arguments that cannot make a batch are usage errors (exit 2) before any work; an --output that
// is not a directory is an output error (exit 1); an empty list an input error (exit 3).
TEST_F(CliBatchTest, UsageErrorsComeBeforeAnyOutput) {
  fs::copy_file(dir_ / "in" / "a.pcd", dir_ / "a.pcd");
  const std::string same = "'" + (dir_ / "a.pcd").string() + "'";
  const std::vector<std::pair<std::string, int>> cases = {
      {"detect " + in("a.pcd") + " " + in("b.pcd"), 2},       // no --output
      {"detect " + in("a.pcd") + " " + same + out_dir(), 2},  // two a.json
      {"detect " + in("a.pcd") + " -" + out_dir(), 2},        // stdin among several
      {"detect" + out_dir(), 2},                              // no input at all
      {"detect " + in("a.pcd") + " " + in("b.pcd") + " --output " + same, 1},  // a file
      {"detect --list '" + write("empty.txt", "# none\n").string() + "'" + out_dir(), 3},
      {"detect --list /dev/zero" + out_dir(), 3},  // not a regular file
  };
  for (const auto& [args, code] : cases) {
    const RunResult r = run(args);
    EXPECT_EQ(r.code, code) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
    EXPECT_TRUE(outputs().empty()) << args;
  }
  // A list on standard input is read up to 16 MiB, not until memory runs out.
  const RunResult r = primgrasp::cli_support::run_shell(
      "'" + std::string(PRIMGRASP_CLI) + "' detect --list -" + out_dir() + " < /dev/zero", dir_);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("is over 16 MiB"), std::string::npos) << r.err;
}
