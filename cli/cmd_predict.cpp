/// `artisan predict --radius R --range D [--sigma S] [--frames N] [--length L] [--arc A]
/// [--json]`: the predicted accuracy of a pipe's model before scanning (modeling/predict.h).
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "artisan/modeling/predict.h"
#include "command.h"

namespace artisan::cli {
namespace {

struct PredictOptions {
  modeling::PredictionInput input;
  bool json = false;
};

void runPredict(const PredictOptions& o) {
  const modeling::CylinderAccuracyPrediction p = modeling::predictCylinderAccuracy(o.input);
  if (o.json) {
    nlohmann::json j;
    j["input"] = {{"radius_m", o.input.radius_m},
                  {"range_m", o.input.range_m},
                  {"sigma_m", o.input.sigma_m},
                  {"frames", o.input.frames},
                  {"length_m", o.input.length_m},
                  {"visible_arc_rad", o.input.visible_arc_rad},
                  {"pixel_spacing_rad", o.input.pixel_spacing_rad}};
    j["ok"] = p.ok;
    if (!p.ok) {
      j["reason"] = p.reason;
    } else {
      j["sigma_radius_m"] = p.sigma_radius_m;
      j["sigma_position_m"] = p.sigma_position_m;
      j["sigma_range_m"] = p.sigma_range_m;
      j["sigma_lateral_m"] = p.sigma_lateral_m;
      j["sigma_axis_rad"] = p.sigma_axis_rad;
      j["point_sigma_m"] = p.point_sigma_m;
      j["points"] = p.points;
      j["pixels_across"] = p.pixels_across;
      j["visible_arc_rad"] = p.visible_arc_rad;
    }
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  if (!p.ok) {
    std::printf("no prediction: %s\n", p.reason.c_str());
    return;
  }
  std::printf(
      "pipe r %.4f m at %.2f m, %d frame(s) at sigma %.4f m (%.4f m per point), length %.2f m\n"
      "%.0f returns (%.1f across), visible arc %.2f rad\n"
      "predicted 1-sigma: radius %.2f mm, axis position %.2f mm (along the view %.2f mm, "
      "across %.2f mm), axis direction %.3f deg\n",
      o.input.radius_m, o.input.range_m, o.input.frames, o.input.sigma_m, p.point_sigma_m,
      o.input.length_m, p.points, p.pixels_across, p.visible_arc_rad, p.sigma_radius_m * 1e3,
      p.sigma_position_m * 1e3, p.sigma_range_m * 1e3, p.sigma_lateral_m * 1e3,
      p.sigma_axis_rad * 180.0 / 3.14159265358979323846);
}

void addPredictCommand(CLI::App& app) {
  auto o = std::make_shared<PredictOptions>();
  CLI::App* cmd = app.add_subcommand(
      "predict", "Predict the accuracy of a pipe's model before scanning (Cramer-Rao bound)");
  cmd->add_option("--radius", o->input.radius_m, "Pipe radius, metres")
      ->required()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--range", o->input.range_m, "Sensor to pipe axis, metres")
      ->required()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--sigma", o->input.sigma_m, "Range noise per frame, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--frames", o->input.frames, "Frames averaged")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--length", o->input.length_m, "Visible pipe length, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--arc", o->input.visible_arc_rad,
                  "Visible arc of the cross-section, radians (default: from the geometry)");
  cmd->add_option("--pixel-spacing", o->input.pixel_spacing_rad,
                  "Angular pixel spacing, radians (default: 60 deg / 256)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", o->json, "Print the prediction as JSON");
  cmd->callback([o] { runPredict(*o); });
}

}  // namespace

ARTISAN_REGISTER_COMMAND(38, addPredictCommand);

}  // namespace artisan::cli
