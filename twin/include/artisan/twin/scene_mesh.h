#pragma once
/// @file
/// Tessellation of a ground-truth scene into triangles, FOR DISPLAY ONLY (renders, previews).
/// Ray casting, signed distances and every accuracy or planning check use the exact analytic
/// shapes of artisan/scenes (DESIGN.md: "No tessellation of analytic shapes: ground truth must be
/// exact"); nothing that measures should ever consume this soup.

#include "artisan/scenes/scene.h"
#include "artisan/twin/export.h"

namespace artisan::twin {

struct SceneMeshParams {
  /// Segments around every circle (cylinders, cones, spheres, torus tubes), >= 8.
  int circle_segments = 48;
  /// Segments along a torus segment's sweep per full turn (scaled by sweep / 2 pi), >= 8.
  int torus_sweep_segments_per_turn = 64;
};

/// Every object of `scene` as triangles in frame W, counter-clockwise seen from outside where
/// the shape has an outside. In the returned soup `solid_index[t]` is the index of triangle t's
/// object in `scene.objects` (so colours come from that object's material). Plane patches give
/// two triangles facing +z_O; open cylinders and torus segments have no end caps; triangle
/// meshes are copied as they are. Throws artisan::Error for segment counts below 8.
TriangleSoup tessellateScene(const scenes::Scene& scene, const SceneMeshParams& params = {});

}  // namespace artisan::twin
