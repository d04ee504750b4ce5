#pragma once
/// @file
/// An IODOX-like process cell generated from a few parameters and a seed: the painted I-beam
/// frame of the Artisan paper's test facility (about 14 ft x 14 ft in plan, three 8-ft stories),
/// open lattice floor grates, process tanks, a pump, valves, control boxes, and pipes of 1/4" to
/// 4" (uninsulated) and up to 8" OD (insulated) routed between equipment nozzles with elbows and
/// tees. Pipes are supported (hangers, stands, riser clamps) and keep clear of each other and of
/// the frame; the routing tries square-cornered (Manhattan) routes in a seeded random order and
/// keeps the first that clears everything placed so far by `pipe_clearance_m` (checked on the
/// exact signed distance at axis samples). A line with no clear route is left out and named in
/// the scene description (with the default seed 13 all 10 lines route; other seeds may leave
/// one or two out).
///
/// Frame: W, z up, origin at the floor under one corner column, the cell spanning
/// [0, width_x_m] x [0, depth_y_m] (column centre lines) and [0, stories * story_height_m].
/// Groups: "frame/...", "grating/level-k", "equipment/...", "pipes/line-k" (one group per line,
/// branches of a tee in the same group), "valves/...", "supports/...".

#include <cstdint>

#include "artisan/scenes/scene.h"

namespace artisan::scenes {

struct IodoxParams {
  /// Varies equipment sizes (+-10 %), the order in which routes are tried, and the layout's
  /// rotation about the cell's vertical centre line (multiples of 90 deg).
  std::uint64_t seed = 13;
  int stories = 3;                 ///< [2, 4]
  double story_height_m = 2.4384;  ///< 8 ft, > 2 m
  double width_x_m = 4.2672;       ///< column centre lines in x, 14 ft, [3, 8] m
  double depth_y_m = 4.2672;       ///< column centre lines in y, 14 ft, [3, 8] m
  double grating_pitch_m = 0.15;   ///< bearing bar spacing, [0.05, 0.5] m (real: 30 mm; coarser
                                   ///< keeps the object count moderate)
  double cross_bar_pitch_m = 0.6;  ///< cross bar spacing, [0.2, 2] m
  double pipe_clearance_m = 0.03;  ///< minimum gap between routed pipes and anything else, > 0
};

/// Throws artisan::Error for parameters out of range.
Scene generateIodox(const IodoxParams& params = {});

}  // namespace artisan::scenes
