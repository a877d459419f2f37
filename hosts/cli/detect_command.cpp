// `primgrasp detect`: one input to stdout or a file, or several inputs (files, directories, a
// list) into a directory with one detector (docs/cli.md, "Batch detection").
#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

#include "commands.h"
#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/error.h"
#include "primgrasp/io.h"
#include "primgrasp/output.h"
#include "primgrasp/registry.h"
#include "standard_output.h"

namespace primgrasp::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kMaxListBytes = std::size_t{16} << 20;  // a list of input paths
constexpr std::size_t kMaxListLine = 4096;                    // PATH_MAX

DeploymentConfig detect_config(const std::string& file, PluginRegistry& registry) {
  return file.empty() ? default_config(registry) : load_config(file, registry);
}

std::string detection_text(const Detection& detection, const DetectArgs& args) {
  DetectionJsonOptions options;
  options.indices = args.indices;
  options.embed_config = args.embed_config;
  return detection_json_text(detection, options);
}

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The PCD and PLY files directly in `dir`, by name; InputError when it holds none.
std::vector<std::string> clouds_in(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string ext = lower(it->path().extension().string());
    if ((ext == ".pcd" || ext == ".ply") && it->is_regular_file(ec)) {
      files.push_back(it->path().string());
    }
  }
  if (ec) throw InputError("cannot read directory '" + dir + "': " + ec.message());
  if (files.empty()) throw InputError("directory '" + dir + "' holds no .pcd or .ply file");
  std::sort(files.begin(), files.end());
  return files;
}

// The whole list, at most kMaxListBytes: a regular file, or standard input for "-".
std::string read_list_text(const std::string& list) {
  std::ifstream file;
  if (list != "-") {
    std::error_code ec;
    if (!fs::is_regular_file(list, ec)) {
      throw InputError("cannot read input list '" + list + "': not a regular file");
    }
    file.open(list, std::ios::binary);
    if (!file) throw InputError("cannot read input list '" + list + "'");
  }
  std::istream& in = list == "-" ? std::cin : file;
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxListBytes) throw InputError("input list '" + list + "' is over 16 MiB");
  }
  if (in.bad()) throw InputError("cannot read input list '" + list + "'");
  return text;
}

// The paths of a list (or "-": standard input), one per line; blank lines and lines starting
// with '#' are skipped, trailing spaces and CR dropped.
std::vector<std::string> read_list(const std::string& list) {
  std::istringstream in(read_list_text(list));
  std::vector<std::string> paths;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.size() > kMaxListLine) {
      throw InputError("input list '" + list + "' line " + std::to_string(number) +
                       ": over 4096 bytes");
    }
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    if (!line.empty() && line[0] != '#') paths.push_back(line);
  }
  return paths;
}

// One input of a batch: the cloud's path and where its detection goes; `error` is set instead
// when the input could not even be listed (a directory that cannot be read).
struct BatchItem {
  std::string input;
  std::string output;
  std::string error;
};

// Every input of the command, directories expanded, each with its output file DIR/STEM.json.
std::vector<BatchItem> batch_items(const DetectArgs& args) {
  std::vector<std::string> named = args.inputs;
  if (!args.list.empty()) {
    const std::vector<std::string> listed = read_list(args.list);
    named.insert(named.end(), listed.begin(), listed.end());
  }
  std::vector<BatchItem> items;
  for (const std::string& path : named) {
    if (path == "-") throw CliUsageError("'-' (standard input) cannot be one of several inputs");
    if (!fs::is_directory(path)) {
      items.push_back({path, "", ""});
      continue;
    }
    try {
      for (const std::string& f : clouds_in(path)) items.push_back({f, "", ""});
    } catch (const InputError& e) {
      items.push_back({path, "", e.what()});
    }
  }
  if (items.empty()) throw InputError("input list '" + args.list + "' names no file");
  return items;
}

// DIR/STEM.json for each item; two inputs of the same stem are a usage error, before any work.
void name_outputs(std::vector<BatchItem>& items, const std::string& dir) {
  std::map<std::string, std::string> owner;  // output file -> the input it is for
  for (BatchItem& item : items) {
    if (!item.error.empty()) continue;
    item.output = (fs::path(dir) / (fs::path(item.input).stem().string() + ".json")).string();
    const auto [it, fresh] = owner.emplace(item.output, item.input);
    if (!fresh) {
      throw CliUsageError("inputs '" + it->second + "' and '" + item.input +
                          "' would both be written to '" + item.output + "'");
    }
  }
}

// The exit code and the one-line message of a failed input.
int report_failure(const std::exception& e) {
  const auto line = [](const char* kind, const char* what) {
    std::cerr << "primgrasp: " << kind << " error: " << what << "\n";
  };
  if (dynamic_cast<const InputError*>(&e)) return line("input", e.what()), kExitInput;
  if (dynamic_cast<const OutputError*>(&e)) return line("output", e.what()), kExitOutput;
  if (dynamic_cast<const PluginError*>(&e)) return line("plugin", e.what()), kExitPlugin;
  if (dynamic_cast<const ConfigError*>(&e)) return line("config", e.what()), kExitUsage;
  std::cerr << "primgrasp: error: " << e.what() << "\n";
  return kExitOther;
}

struct FrameTime {
  double load_ms = 0.0;
  double detect_ms = 0.0;  // Detector::detect
  double write_ms = 0.0;   // the JSON, written
};

// Loads, detects and writes one input; throws the exceptions of primgrasp/error.h.
FrameTime detect_one(const Detector& detector, const BatchItem& item, const DetectArgs& args,
                     std::size_t& objects) {
  if (!item.error.empty()) throw InputError(item.error);
  FrameTime t;
  Clock::time_point start = Clock::now();
  const PointCloud cloud = load_cloud(item.input);
  t.load_ms = ms_since(start);
  start = Clock::now();
  const Detection detection = detector.detect(cloud, item.input);
  t.detect_ms = ms_since(start);
  start = Clock::now();
  write_file_atomic(item.output, detection_text(detection, args));
  t.write_ms = ms_since(start);
  objects = detection.objects.size();
  return t;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// "1 input", "2 inputs".
std::string count(std::size_t n, const char* noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string ms(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << v << " ms";
  return s.str();
}

// The last line: inputs, failures and the median time per frame of the inputs written.
void report_batch(std::size_t inputs, const std::vector<FrameTime>& times) {
  std::vector<double> load, detect, total;
  for (const FrameTime& t : times) {
    load.push_back(t.load_ms);
    detect.push_back(t.detect_ms);
    total.push_back(t.load_ms + t.detect_ms + t.write_ms);
  }
  std::cerr << "detect: " << count(inputs, "input") << ", " << times.size() << " written, "
            << inputs - times.size() << " failed; median per frame: load " << ms(median(load))
            << ", detect " << ms(median(detect)) << ", total " << ms(median(total)) << "\n";
}

int run_detect_batch(const DetectArgs& args, bool quiet) {
  if (args.output.empty()) {
    throw CliUsageError(
        "several inputs, a directory or --list need --output DIR, the directory to write into");
  }
  std::vector<BatchItem> items = batch_items(args);
  name_outputs(items, args.output);
  PluginRegistry registry;
  const DeploymentConfig config = detect_config(args.config, registry);
  const Detector detector(config, registry);
  if (!fs::is_directory(args.output)) {
    throw OutputError("cannot write into '" + args.output + "': not a directory");
  }
  int code = kExitOk;
  std::vector<FrameTime> times;
  for (const BatchItem& item : items) {
    try {
      std::size_t objects = 0;
      const FrameTime t = detect_one(detector, item, args, objects);
      times.push_back(t);
      if (quiet) continue;
      std::cerr << "detect: " << item.input << " -> " << item.output << ": "
                << count(objects, "object") << ", load " << ms(t.load_ms) << ", detect "
                << ms(t.detect_ms) << "\n";
    } catch (const std::exception& e) {
      const int failed = report_failure(e);
      if (code == kExitOk) code = failed;
    }
  }
  if (!quiet) report_batch(items.size(), times);
  return code;
}

bool is_batch(const DetectArgs& args) {
  return args.inputs.size() != 1 || !args.list.empty() ||
         (args.inputs[0] != "-" && fs::is_directory(args.inputs[0]));
}

}  // namespace

int run_detect(const DetectArgs& args, bool quiet) {
  if (is_batch(args)) return run_detect_batch(args, quiet);
  PluginRegistry registry;
  const DeploymentConfig config = detect_config(args.config, registry);
  const Detector detector(config, registry);
  // Opened (and checked) before the work, so that a bad --output fails fast.
  std::unique_ptr<OutputFile> out;
  if (!args.output.empty()) out = std::make_unique<OutputFile>(args.output);
  const PointCloud cloud = load_cloud(args.inputs[0]);
  const std::string text = detection_text(detector.detect(cloud, args.inputs[0]), args);
  if (out) {
    out->write(text);
    out->commit();
  } else {
    write_stdout(text);
  }
  return kExitOk;
}

}  // namespace primgrasp::cli
