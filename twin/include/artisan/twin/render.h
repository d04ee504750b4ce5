#pragma once
/// @file
/// Offscreen pictures of the twin for people: the world model's solids (coloured by type and
/// status), optionally the ground-truth scene (overlaid semi-transparent, or side by side), a
/// robot as link solids, and a path (the robot at several waypoints, a tool polyline).
///
/// Rendering is software OpenGL through OSMesa (Mesa's off-screen library): no X display, no
/// GPU, works headless. Legacy fixed-function GL, two directional lights attached to the camera,
/// flat-coloured triangles with smooth normals inside a crease angle.
///
/// Usage: fill a ViewContent with the add* builders, then render() and writePng():
///   ViewContent view;
///   addWorld(view, world);
///   addScene(view, truth, /*opacity=*/0.35);
///   writePng(render(view, {}), "view.png");
/// The builders only append triangles; what is drawn is exactly what the content holds.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <optional>
#include <span>
#include <vector>

#include "artisan/scenes/scene.h"
#include "artisan/twin/collision_world.h"
#include "artisan/twin/export.h"
#include "artisan/twin/scene_mesh.h"
#include "artisan/twin/solids.h"
#include "artisan/twin/world_model.h"

namespace artisan::twin {

/// A pinhole camera at p_W_eye looking at p_W_target; `up_W` (projected orthogonal to the view
/// direction) points to the top of the picture. The picture's right is view x up.
struct Camera {
  Eigen::Vector3d p_W_eye{4.0, -4.0, 3.0};
  Eigen::Vector3d p_W_target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up_W = Eigen::Vector3d::UnitZ();
  /// Full vertical field of view, radians, in (0, pi).
  double vertical_fov_rad = 45.0 * std::numbers::pi / 180.0;
};

/// Where a world point lands in a width_px x height_px picture of `camera`: x_px to the right
/// and y_px down from the picture's top-left corner (pixel (c, r) covers [c, c+1) x [r, r+1)).
/// std::nullopt for points at or behind the eye. Throws on a degenerate camera (see render()).
std::optional<Eigen::Vector2d> projectToPixel(const Camera& camera, int width_px, int height_px,
                                              const Eigen::Vector3d& p_W);

/// Viewing direction of the default camera: the eye sits at this azimuth (about +z_W from +x_W)
/// and elevation (above the horizontal) as seen from the target. A 3/4 view from -y, above.
struct ViewDirection {
  double azimuth_rad = -55.0 * std::numbers::pi / 180.0;
  double elevation_rad = 28.0 * std::numbers::pi / 180.0;  ///< in (-pi/2, pi/2)
};

/// A camera looking from `direction` at the points, at the smallest distance that keeps every
/// point inside the picture with a 5% margin, for the given aspect (width / height) and vertical
/// field of view; the target is moved sideways so the points' picture is centred. Throws on no
/// points, a non-finite point, or a bad aspect, fov or elevation.
Camera framingCamera(std::span<const Eigen::Vector3d> points_W, double aspect,
                     double vertical_fov_rad = 45.0 * std::numbers::pi / 180.0,
                     const ViewDirection& direction = {});
/// The same for the eight corners of `box_W`.
Camera framingCamera(const Eigen::AlignedBox3d& box_W, double aspect,
                     double vertical_fov_rad = 45.0 * std::numbers::pi / 180.0,
                     const ViewDirection& direction = {});

/// Triangles with a colour per triangle (RGB, each channel in [0, 1]) and one opacity.
struct ColoredMesh {
  TriangleSoup soup;  ///< soup.solid_index is not used by the renderer
  std::vector<Eigen::Vector3d> triangle_rgb;
  /// In (0, 1]; below 1 the mesh is blended over the opaque content, far triangles first.
  double opacity = 1.0;
};

/// A polyline in W drawn unlit on top of the depth-tested content (hidden where behind solids).
struct Polyline {
  std::vector<Eigen::Vector3d> points_W;
  Eigen::Vector3d rgb{0.85, 0.1, 0.1};
  double width_px = 3.0;    ///< line width in output pixels, > 0
  bool mark_points = true;  ///< also draw a dot at every point (waypoints)
};

/// Everything one picture shows, in frame W.
struct ViewContent {
  std::vector<ColoredMesh> meshes;
  std::vector<Polyline> polylines;
  /// Bounding box of all vertices and polyline points (empty box when there are none).
  Eigen::AlignedBox3d bounds_W() const;
  /// Every vertex used by a triangle and every polyline point (for framing).
  std::vector<Eigen::Vector3d> points_W() const;
};

/// How the world model is drawn. Colours: planes blue, cylinders orange; candidates paler than
/// accepted; rejected (only with show_rejected) red.
struct WorldStyle {
  SolidParams solids;          ///< the same solids the collision world and exports use
  bool show_rejected = false;  ///< also draw rejected primitives (in red)
  double opacity = 1.0;        ///< in (0, 1]
  int cylinder_segments = 48;  ///< >= 8
};

/// Display colour of a world primitive by type and status (RGB in [0, 1]).
Eigen::Vector3d worldPrimitiveColor(const WorldPrimitive& primitive);

/// Appends the world model's solids (twin/solids.h) coloured by type and status.
void addWorld(ViewContent& view, const WorldModel& world, const WorldStyle& style = {});

/// Appends the ground-truth scene tessellated for display (twin/scene_mesh.h), each object in its
/// material colour, with the given opacity in (0, 1].
void addScene(ViewContent& view, const scenes::Scene& scene, double opacity = 1.0,
              const SceneMeshParams& params = {});

/// Appends solids in W (robot links, markers) in one colour.
void addSolids(ViewContent& view, const std::vector<Solid>& solids_W, const Eigen::Vector3d& rgb,
               double opacity = 1.0, int cylinder_segments = 32);

/// Appends capsules in W (the planning module's link geometry): a tube with two spheres.
void addCapsules(ViewContent& view, const std::vector<Capsule>& capsules_W,
                 const Eigen::Vector3d& rgb, double opacity = 1.0, int segments = 24);

/// How a robot path is drawn: the robot at every waypoint, coloured from start_rgb to end_rgb.
struct PathStyle {
  Eigen::Vector3d start_rgb{0.15, 0.7, 0.3};
  Eigen::Vector3d end_rgb{0.75, 0.2, 0.65};
  /// Opacity of the intermediate poses, (0, 1]; the first and last poses are opaque.
  double intermediate_opacity = 0.45;
  int segments = 24;    ///< around cylinders and capsules, >= 8
  Polyline tool_trace;  ///< style of the tool polyline (its points are ignored)
};

/// The hooks for path previews (planning module): `link_solids_W[k]` (or `link_capsules_W[k]`)
/// is the robot's link geometry in W at waypoint k, e.g. from forward kinematics.
/// `p_W_tool_trace` (empty, or >= 2 points, e.g. the end effector sampled along the path) is
/// drawn as a polyline on top.
void addRobotPath(ViewContent& view, const std::vector<std::vector<Solid>>& link_solids_W,
                  const std::vector<Eigen::Vector3d>& p_W_tool_trace = {},
                  const PathStyle& style = {});
void addRobotPath(ViewContent& view, const std::vector<std::vector<Capsule>>& link_capsules_W,
                  const std::vector<Eigen::Vector3d>& p_W_tool_trace = {},
                  const PathStyle& style = {});

/// An 8-bit RGB picture, row-major, row 0 at the top, 3 bytes per pixel.
struct RgbImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> rgb;
  std::array<std::uint8_t, 3> at(int x_px, int y_px) const;
};

struct RenderParams {
  int width_px = 1024;  ///< in [1, 8192]
  int height_px = 768;  ///< in [1, 8192]
  /// The camera; std::nullopt frames the content's points with framingCamera().
  std::optional<Camera> camera;
  /// Used by the default camera only.
  ViewDirection default_view;
  double default_vertical_fov_rad = 45.0 * std::numbers::pi / 180.0;
  Eigen::Vector3d background_rgb{0.96, 0.96, 0.97};
  /// false: every triangle is drawn in exactly its colour, unlit (masks, tests).
  bool lighting = true;
  /// Render at N times the size in each direction and average N x N blocks (anti-aliasing),
  /// in [1, 4].
  int supersampling = 2;
};

/// Renders `view`. Throws artisan::Error on bad parameters (sizes, a camera whose eye is at its
/// target or whose up is along the view, fov outside (0, pi)), on content that is empty when no
/// camera is given, or when OSMesa cannot create its context. One OSMesa context per call:
/// calls from different threads are independent.
RgbImage render(const ViewContent& view, const RenderParams& params = {});

/// `left` and `right` next to each other (heights must match).
RgbImage sideBySide(const RgbImage& left, const RgbImage& right);

/// Writes the picture as PNG, atomically (artisan/common/png.h).
void writePng(const RgbImage& image, const std::filesystem::path& path);

}  // namespace artisan::twin
