/// `artisan scan SCENE [--pose x,y,z,roll,pitch,yaw | --view NAME] [--frames N] [--seed S]
///  [--noise SIGMA] [--resolution W,H] [--fov AZ,EL] [--range MIN,MAX] [--ideal] [--threads N]
///  -o DIR [--json]`: simulated Perceptron frames of a
/// ground-truth scene, written as organized PCD files with range, reflectance and label pictures.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "artisan/common/cancel.h"
#include "artisan/common/error.h"
#include "artisan/scenes/scene_file.h"
#include "artisan/sensorsim/scanner.h"
#include "cli_util.h"
#include "command.h"

namespace artisan::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ScanOptions {
  std::string scene;
  std::string pose;  ///< "x,y,z,roll,pitch,yaw", metres and degrees
  std::string view;
  std::string out_dir;
  int frames = 1;
  std::uint64_t seed = 1;
  double noise_sigma_m = -1.0;  ///< < 0: the scanner's default
  std::string resolution;       ///< "width,height" in pixels; empty: 256,256
  std::string fov_deg;          ///< "azimuth,elevation" in degrees; empty: 60,60
  std::string range_m;          ///< "min,max" in metres; empty: 2,40
  bool ideal = false;
  int threads = 0;
  bool json_output = false;
};

Eigen::Isometry3d poseFromOption(const std::string& text) {
  const std::vector<double> v = parseNumberList(text, 6, "--pose");
  constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.linear() = scenes::rotationFromRpy(Eigen::Vector3d(v[3], v[4], v[5]) * kDegToRad);
  X_WS.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return X_WS;
}

void runScan(const ScanOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path scene_path = scenes::resolveScene(o.scene, sourceDir());
  const scenes::Scene scene = scenes::loadScene(scene_path);

  Eigen::Isometry3d X_WS;
  std::string pose_name;
  if (!o.pose.empty()) {
    X_WS = poseFromOption(o.pose);
    pose_name = "--pose " + o.pose;
  } else {
    const scenes::SensorPose& pose = scenes::findSensorPose(scene, o.view);
    X_WS = pose.X_WS;
    pose_name = pose.name;
  }

  sensorsim::ScannerParams params;
  if (!o.resolution.empty()) {
    const std::vector<double> v = parseNumberList(o.resolution, 2, "--resolution");
    for (const double x : v) {
      ARTISAN_THROW_UNLESS(x == std::floor(x) && x >= 1 && x <= 32768,
                           "--resolution: width and height must be whole numbers in 1..32768, got ",
                           o.resolution);
    }
    params.width = static_cast<int>(v[0]);
    params.height = static_cast<int>(v[1]);
  }
  if (!o.fov_deg.empty()) {
    const std::vector<double> v = parseNumberList(o.fov_deg, 2, "--fov");
    ARTISAN_THROW_UNLESS(v[0] > 0 && v[0] < 360 && v[1] > 0 && v[1] < 180,
                         "--fov: azimuth must be in (0, 360) and elevation in (0, 180) degrees, "
                         "got ",
                         o.fov_deg);
    constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
    params.fov_azimuth_rad = v[0] * kDegToRad;
    params.fov_elevation_rad = v[1] * kDegToRad;
  }
  if (!o.range_m.empty()) {
    const std::vector<double> v = parseNumberList(o.range_m, 2, "--range");
    params.min_range_m = v[0];
    params.max_range_m = v[1];
  }
  if (o.noise_sigma_m >= 0) params.noise.range_sigma_m = o.noise_sigma_m;
  if (o.ideal) params = params.ideal();
  params.num_threads = o.threads;
  ARTISAN_THROW_UNLESS(o.frames >= 1, "--frames must be >= 1, got ", o.frames);
  const sensorsim::Scanner scanner(scene, params);

  const fs::path out(o.out_dir);
  OutputGuard guard;  // Ctrl-C, --time-limit or an error: no partial sequence is left behind
  guard.directory(out);
  ensureDirectory(out);
  const bool progress = o.frames > 1 && ::isatty(STDERR_FILENO);
  json frames_json = json::array();
  std::size_t total_valid = 0;
  for (int k = 0; k < o.frames; ++k) {
    if (progress) {
      std::fprintf(stderr, "\rscanning frame %d/%d", k + 1, o.frames);
      std::fflush(stderr);
    }
    throwIfCancelled("scan (frame " + std::to_string(k + 1) + " of " + std::to_string(o.frames) +
                     ")");
    const sensorsim::SimulatedFrame frame = scanner.scanFrame(X_WS, o.seed, k);
    char stem[32];
    std::snprintf(stem, sizeof(stem), "frame-%03d", k);
    const sensorsim::FrameFiles files = sensorsim::saveFrame(out, stem, frame, params);
    std::size_t valid = 0, mixed = 0, dropouts = 0;
    for (const std::uint8_t f : frame.flags) {
      valid += (f & sensorsim::kPixelReturn) != 0;
      mixed += (f & sensorsim::kPixelMixed) != 0;
      dropouts += (f & sensorsim::kPixelDropout) != 0;
    }
    total_valid += valid;
    frames_json.push_back({{"index", k},
                           {"time_s", frame.time_s},
                           {"pcd", files.pcd.string()},
                           {"range_png", files.range_png.string()},
                           {"reflectance_png", files.reflectance_png.string()},
                           {"label_png", files.label_png.string()},
                           {"label_pgm", files.label_pgm.string()},
                           {"surface_pgm", files.surface_pgm.string()},
                           {"valid_points", valid},
                           {"mixed_pixels", mixed},
                           {"dropouts", dropouts}});
  }
  if (progress) std::fprintf(stderr, "\r%*s\r", 40, "");
  guard.commit();
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Eigen::Vector3d p = X_WS.translation();
  const std::size_t pixels = static_cast<std::size_t>(params.width) * params.height;
  if (o.json_output) {
    const json summary = {
        {"scene", scene.name},
        {"scene_file", scene_path.string()},
        {"pose", pose_name},
        {"X_WS_translation", {p.x(), p.y(), p.z()}},
        {"width", params.width},
        {"height", params.height},
        {"seed", o.seed},
        {"ideal", o.ideal},
        {"range_sigma_m", params.noise.range_noise ? params.noise.range_sigma_m : 0.0},
        {"output_dir", out.string()},
        {"elapsed_s", elapsed_s},
        {"frames", frames_json}};
    std::printf("%s\n", summary.dump(2).c_str());
  } else {
    std::printf("scanned %s (%s) from %s at (%.3f, %.3f, %.3f) m\n", scene.name.c_str(),
                scene_path.string().c_str(), pose_name.c_str(), p.x(), p.y(), p.z());
    std::printf(
        "%d frame(s) of %dx%d, %s, seed %llu: %.1f%% valid returns on average\n", o.frames,
        params.width, params.height,
        o.ideal ? "ideal (no artefacts)"
                : ("range sigma " + std::to_string(params.noise.range_sigma_m) + " m").c_str(),
        static_cast<unsigned long long>(o.seed),
        100.0 * static_cast<double>(total_valid) / (static_cast<double>(pixels) * o.frames));
    std::printf(
        "wrote %s/frame-000.pcd%s (+ -range.png, -reflectance.png, -label.png, "
        "-label.pgm) in %.2f s\n",
        out.string().c_str(), o.frames > 1 ? " ..." : "", elapsed_s);
  }
}

void addScanCommand(CLI::App& app) {
  auto options = std::make_shared<ScanOptions>();
  CLI::App* cmd = app.add_subcommand(
      "scan",
      "Simulate a Perceptron-class laser scanner (256x256, 60x60 deg, 2-40 m) in a scene and "
      "write organized PCD frames plus range, reflectance and label pictures");
  cmd->add_option("SCENE", options->scene,
                  "bundled scene name (e.g. iodox) or path to a scene .yaml file")
      ->required();
  auto* pose = cmd->add_option("--pose", options->pose,
                               "sensor pose x,y,z,roll,pitch,yaw: position in metres, angles in "
                               "DEGREES (fixed axes, R = Rz(yaw) Ry(pitch) Rx(roll)); x_S is "
                               "the boresight, y_S left, z_S up");
  cmd->add_option("--view", options->view, "named sensor pose of the scene (default: its first)")
      ->excludes(pose);
  cmd->add_option("--frames", options->frames,
                  "number of frames (2 Hz sequence, independent noise)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", options->seed, "random seed (same seed: bit-identical frames)");
  cmd->add_option("--noise", options->noise_sigma_m,
                  "range noise standard deviation in metres (default 0.06)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--resolution", options->resolution,
                  "image size width,height in pixels (default 256,256)");
  cmd->add_option("--fov", options->fov_deg,
                  "field of view azimuth,elevation in DEGREES (default 60,60)");
  cmd->add_option("--range", options->range_m,
                  "range window min,max in metres (default 2,40): returns outside it are dropped");
  cmd->add_flag("--ideal", options->ideal,
                "turn every artefact off (noise, mixed pixels, dropouts, quantisation): exact "
                "ranges");
  cmd->add_option("--threads", options->threads, "ray-casting threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("-o,--output", options->out_dir, "output directory (created if needed)")
      ->required();
  cmd->add_flag("--json", options->json_output, "print a machine-readable summary");
  cmd->callback([options] { runScan(*options); });
}

}  // namespace

ARTISAN_REGISTER_COMMAND(20, addScanCommand);

}  // namespace artisan::cli
