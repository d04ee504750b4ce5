// Fuzzes the scene file parser (artisan::scenes::parseScene, behind loadScene and every command
// taking a SCENE): any text either gives a scene of finite poses or throws artisan::Error. A
// yaml-cpp exception or any other escaping exception is a bug.
//
// The origin's directory does not exist, so relative mesh paths are refused; absolute ones
// would be imported through assimp (the fuzzer is unlikely to guess one).
#include <cstddef>
#include <cstdint>
#include <string>

#include "artisan/common/error.h"
#include "artisan/scenes/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const artisan::scenes::Scene scene =
        artisan::scenes::parseScene(text, "/nonexistent-artisan-fuzz/fuzz.yaml");
    for (const artisan::scenes::Object& object : scene.objects) {
      ARTISAN_DEMAND(!object.name.empty());
      ARTISAN_DEMAND(object.X_WO.matrix().allFinite());
    }
    for (const artisan::scenes::SensorPose& pose : scene.sensor_poses) {
      ARTISAN_DEMAND(pose.X_WS.matrix().allFinite());
    }
  } catch (const artisan::Error&) {
    // Bad input, reported as it should be.
  }
  return 0;
}
