#pragma once
/// @file
/// The world model: reconstructed primitives with provenance and accept/reject status, and its
/// JSON file (DESIGN.md "World model file"). Frame W is the frame of the scans it came from.

#include <filesystem>
#include <string>
#include <vector>

#include "artisan/modeling/connectivity.h"
#include "artisan/modeling/primitive.h"

namespace artisan::twin {

enum class Status { kCandidate, kAccepted, kRejected };

struct WorldPrimitive {
  modeling::Primitive primitive;
  Status status = Status::kCandidate;
  std::vector<std::string> source_scans;  ///< files the points came from
};

struct WorldModel {
  static constexpr int kFormatVersion = 1;
  std::vector<WorldPrimitive> primitives;
  /// How the cylinders join (pipe runs, modeling/connectivity.h); JSON "joints", optional.
  /// Each names two cylinders of `primitives`.
  std::vector<modeling::PipeJoint> joints;
  /// Valves: a body (sphere or box) with the pipes that end at it and its parts
  /// (modeling::findValves); JSON "valves", optional. Each names primitives of `primitives`.
  std::vector<modeling::ValveComposite> valves;
};

/// Finds the joints between the world's cylinders (modeling::findPipeJoints) and its valves
/// (modeling::findValves) and stores them in world.joints and world.valves, replacing any there.
void connectPipes(WorldModel& world, const modeling::PipeConnectivityParams& params = {});

/// Reads a world JSON file; throws artisan::Error naming the file and the problem on any
/// malformed, unknown-version, NaN or out-of-range content.
WorldModel loadWorld(const std::filesystem::path& path);
/// Writes atomically (temporary file, then rename): never a half-written file.
void saveWorld(const WorldModel& world, const std::filesystem::path& path);

std::string toString(Status status);

/// The JSON text of a world model, and back (`file` names the source in error messages).
std::string worldToJsonString(const WorldModel& world);
WorldModel worldFromJsonString(const std::string& text, const std::string& file);

}  // namespace artisan::twin
