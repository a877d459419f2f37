// A scene YAML of the virtual sensor as `synth` takes it: parsed once, each object's keys and
// the schema checked, turned into a Scene; rendered too when its image is small (at most 32 x 32)
// and it places no mesh file, so that runs stay fast and the fuzzer reads no file.
#include <cstddef>
#include <cstdint>
#include <string>

#include "config/yaml_schema.h"
#include "primgrasp/error.h"
#include "synth/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace primgrasp;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const YAML::Node root = config::parse_yaml_string(text, "fuzz.yaml");
    const synth::Scene scene = synth::scene_from_yaml(root, "fuzz.yaml", "/nonexistent");
    bool small = static_cast<long>(scene.sensor.width) * scene.sensor.height <= 32 * 32;
    for (const synth::ObjectSpec& o : scene.objects)
      small = small && o.cls != synth::ObjectClass::kMesh;
    if (small) (void)synth::render(scene);
  } catch (const ConfigError&) {
  } catch (const InputError&) {
  }
  return 0;
}
