#include "artisan/twin/render.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "artisan/common/error.h"
#include "artisan/common/png.h"

namespace artisan::twin {
namespace {

/// Camera frame C: x_C to the picture's right, y_C up, z_C towards the viewer (OpenGL's eye
/// frame). Validates the camera.
Eigen::Isometry3d cameraPose(const Camera& camera) {
  ARTISAN_THROW_UNLESS(
      camera.p_W_eye.allFinite() && camera.p_W_target.allFinite() && camera.up_W.allFinite(),
      "camera: non-finite eye, target or up");
  ARTISAN_THROW_UNLESS(camera.vertical_fov_rad > 0 && camera.vertical_fov_rad < std::numbers::pi,
                       "camera: vertical_fov_rad must be in (0, pi), got ",
                       camera.vertical_fov_rad);
  const Eigen::Vector3d view = camera.p_W_target - camera.p_W_eye;
  ARTISAN_THROW_UNLESS(view.norm() > 1e-9, "camera: eye and target coincide at [",
                       camera.p_W_eye.transpose(), "]");
  const Eigen::Vector3d forward = view.normalized();
  const Eigen::Vector3d right = forward.cross(camera.up_W);
  ARTISAN_THROW_UNLESS(right.norm() > 1e-9 * camera.up_W.norm() && camera.up_W.norm() > 0,
                       "camera: up [", camera.up_W.transpose(),
                       "] is zero or along the view direction [", forward.transpose(), "]");
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = right.normalized();
  X_WC.linear().col(1) = X_WC.linear().col(0).cross(forward);
  X_WC.linear().col(2) = -forward;
  X_WC.translation() = camera.p_W_eye;
  return X_WC;
}

void checkOpacity(double opacity, const char* what) {
  ARTISAN_THROW_UNLESS(opacity > 0 && opacity <= 1, what, ": opacity must be in (0, 1], got ",
                       opacity);
}

/// Per-corner normals: the average of the face normals around the corner's vertex that are
/// within `crease_rad` of the corner's own face (smooth cylinders, sharp box edges).
std::vector<Eigen::Vector3f> cornerNormals(const TriangleSoup& soup, double crease_rad) {
  const std::size_t nt = soup.triangles.size();
  std::vector<Eigen::Vector3d> face(nt);
  std::vector<std::vector<int>> around(soup.vertices_W.size());
  for (std::size_t t = 0; t < nt; ++t) {
    const Eigen::Vector3i& tri = soup.triangles[t];
    const Eigen::Vector3d& a = soup.vertices_W[tri[0]];
    const Eigen::Vector3d n = (soup.vertices_W[tri[1]] - a).cross(soup.vertices_W[tri[2]] - a);
    face[t] = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
    for (int k = 0; k < 3; ++k) around[tri[k]].push_back(static_cast<int>(t));
  }
  const double cos_crease = std::cos(crease_rad);
  std::vector<Eigen::Vector3f> normals(3 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int other : around[soup.triangles[t][k]]) {
        if (face[other].dot(face[t]) >= cos_crease) sum += face[other];
      }
      normals[3 * t + k] = (sum.norm() > 0 ? sum.normalized() : face[t]).cast<float>();
    }
  }
  return normals;
}

/// Owns an OSMesa context and its colour buffer; current while alive.
class OffscreenContext {
 public:
  OffscreenContext(int width_px, int height_px)
      : buffer_(static_cast<std::size_t>(width_px) * height_px * 4) {
    context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    ARTISAN_THROW_UNLESS(context_ != nullptr, "render: OSMesaCreateContextExt failed");
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_px, height_px)) {
      OSMesaDestroyContext(context_);
      ARTISAN_THROW("render: OSMesaMakeCurrent failed for ", width_px, " x ", height_px, " pixels");
    }
  }
  ~OffscreenContext() { OSMesaDestroyContext(context_); }
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;
  /// RGBA, row 0 at the bottom (OSMesa's default Y_UP).
  const std::vector<GLubyte>& buffer() const { return buffer_; }

 private:
  std::vector<GLubyte> buffer_;
  OSMesaContext context_ = nullptr;
};

/// Vertex arrays for glDrawArrays(GL_TRIANGLES): three corners per triangle.
struct TriangleArrays {
  std::vector<float> position, normal, color;
  void add(const Eigen::Vector3d& p, const Eigen::Vector3f& n, const Eigen::Vector3d& rgb,
           double alpha) {
    position.insert(position.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                                     static_cast<float>(p.z())});
    normal.insert(normal.end(), {n.x(), n.y(), n.z()});
    color.insert(color.end(), {static_cast<float>(rgb.x()), static_cast<float>(rgb.y()),
                               static_cast<float>(rgb.z()), static_cast<float>(alpha)});
  }
  void draw() const {
    if (position.empty()) return;
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, position.data());
    glNormalPointer(GL_FLOAT, 0, normal.data());
    glColorPointer(4, GL_FLOAT, 0, color.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(position.size() / 3));
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
  }
};

/// Column-major 4x4 for glLoadMatrixd.
std::array<double, 16> columnMajor(const Eigen::Matrix4d& m) {
  std::array<double, 16> out{};
  Eigen::Map<Eigen::Matrix4d>(out.data()) = m;
  return out;
}

void setUpLights() {
  // Lights are given in the eye frame (identity modelview), so they follow the camera: a key
  // light from the upper left behind the viewer and a weaker fill from the right.
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  const GLfloat ambient[] = {0.28f, 0.28f, 0.28f, 1.0f};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  const GLfloat key_position[] = {-0.45f, 0.65f, 1.0f, 0.0f};
  const GLfloat key_diffuse[] = {0.72f, 0.72f, 0.70f, 1.0f};
  const GLfloat fill_position[] = {0.7f, -0.2f, 0.5f, 0.0f};
  const GLfloat fill_diffuse[] = {0.25f, 0.25f, 0.28f, 1.0f};
  const GLfloat black[] = {0.0f, 0.0f, 0.0f, 1.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, key_position);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, key_diffuse);
  glLightfv(GL_LIGHT0, GL_AMBIENT, black);
  glLightfv(GL_LIGHT0, GL_SPECULAR, black);
  glLightfv(GL_LIGHT1, GL_POSITION, fill_position);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
  glLightfv(GL_LIGHT1, GL_AMBIENT, black);
  glLightfv(GL_LIGHT1, GL_SPECULAR, black);
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHT1);
  glEnable(GL_LIGHTING);
  glEnable(GL_NORMALIZE);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_COLOR_MATERIAL);
  const GLfloat no_specular[] = {0.0f, 0.0f, 0.0f, 1.0f};
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, no_specular);
}

Eigen::Vector3d lerp(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t) {
  return a + (b - a) * t;
}

}  // namespace

std::optional<Eigen::Vector2d> projectToPixel(const Camera& camera, int width_px, int height_px,
                                              const Eigen::Vector3d& p_W) {
  ARTISAN_THROW_UNLESS(width_px > 0 && height_px > 0, "projectToPixel: bad size ", width_px, " x ",
                       height_px);
  const Eigen::Vector3d p_C = cameraPose(camera).inverse() * p_W;
  const double depth = -p_C.z();
  if (!(depth > 0)) return std::nullopt;
  // Focal length in pixels from the vertical field of view; square pixels.
  const double f_px = 0.5 * height_px / std::tan(0.5 * camera.vertical_fov_rad);
  return Eigen::Vector2d(0.5 * width_px + f_px * p_C.x() / depth,
                         0.5 * height_px - f_px * p_C.y() / depth);
}

Camera framingCamera(std::span<const Eigen::Vector3d> points_W, double aspect,
                     double vertical_fov_rad, const ViewDirection& direction) {
  Eigen::AlignedBox3d box_W;
  for (const auto& p : points_W) {
    ARTISAN_THROW_UNLESS(p.allFinite(), "framingCamera: non-finite point [", p.transpose(), "]");
    box_W.extend(p);
  }
  ARTISAN_THROW_UNLESS(!box_W.isEmpty(), "framingCamera: no points to frame");
  ARTISAN_THROW_UNLESS(aspect > 0 && std::isfinite(aspect),
                       "framingCamera: aspect must be > 0, got ", aspect);
  ARTISAN_THROW_UNLESS(vertical_fov_rad > 0 && vertical_fov_rad < std::numbers::pi,
                       "framingCamera: vertical_fov_rad must be in (0, pi), got ",
                       vertical_fov_rad);
  ARTISAN_THROW_UNLESS(std::abs(direction.elevation_rad) < 0.5 * std::numbers::pi - 1e-6,
                       "framingCamera: elevation_rad must be in (-pi/2, pi/2), got ",
                       direction.elevation_rad);
  Camera camera;
  camera.vertical_fov_rad = vertical_fov_rad;
  camera.p_W_target = box_W.center();
  const Eigen::Vector3d to_eye(std::cos(direction.elevation_rad) * std::cos(direction.azimuth_rad),
                               std::cos(direction.elevation_rad) * std::sin(direction.azimuth_rad),
                               std::sin(direction.elevation_rad));
  // Camera axes for this direction (as cameraPose builds them) to measure the points in.
  const Eigen::Vector3d z = to_eye;
  const Eigen::Vector3d x = (-z).cross(camera.up_W).normalized();
  const Eigen::Vector3d y = x.cross(-z);
  constexpr double kMargin = 0.95;  // points stay inside 95% of the half-width and half-height
  const double tan_y = kMargin * std::tan(0.5 * vertical_fov_rad);
  const double tan_x = aspect * tan_y;
  const double radius = 0.5 * box_W.diagonal().norm();
  double distance = 0.0;
  // A point q (relative to the target) is seen at depth d - q.z from an eye at distance d; it
  // fits when |q.x| <= tan_x (d - q.z) and |q.y| <= tan_y (d - q.z). Fit the distance, centre
  // the points' picture by moving the target sideways, and fit again (the last step is a fit,
  // so some point touches the margin).
  constexpr int kCentringRounds = 2;
  for (int round = 0; round <= kCentringRounds; ++round) {
    distance = 0.0;
    for (const auto& p : points_W) {
      const Eigen::Vector3d q = p - camera.p_W_target;
      const double qx = q.dot(x), qy = q.dot(y), qz = q.dot(z);
      distance = std::max(distance, qz + std::max(std::abs(qx) / tan_x, std::abs(qy) / tan_y));
    }
    distance = std::max(distance, 1e-3 + radius);  // the eye stays outside the points' box
    if (round == kCentringRounds) break;
    double u_min = std::numeric_limits<double>::infinity(), u_max = -u_min;
    double v_min = u_min, v_max = -u_min;
    for (const auto& p : points_W) {
      const Eigen::Vector3d q = p - camera.p_W_target;
      const double depth = distance - q.dot(z);
      u_min = std::min(u_min, q.dot(x) / depth), u_max = std::max(u_max, q.dot(x) / depth);
      v_min = std::min(v_min, q.dot(y) / depth), v_max = std::max(v_max, q.dot(y) / depth);
    }
    camera.p_W_target += distance * (0.5 * (u_min + u_max) * x + 0.5 * (v_min + v_max) * y);
  }
  camera.p_W_eye = camera.p_W_target + distance * to_eye;
  return camera;
}

Camera framingCamera(const Eigen::AlignedBox3d& box_W, double aspect, double vertical_fov_rad,
                     const ViewDirection& direction) {
  ARTISAN_THROW_UNLESS(!box_W.isEmpty() && box_W.min().allFinite() && box_W.max().allFinite(),
                       "framingCamera: empty or non-finite bounding box");
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) {
    corners.push_back(box_W.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));
  }
  return framingCamera(corners, aspect, vertical_fov_rad, direction);
}

std::vector<Eigen::Vector3d> ViewContent::points_W() const {
  std::vector<Eigen::Vector3d> points;
  for (const auto& mesh : meshes) {
    for (const auto& t : mesh.soup.triangles) {
      for (int k = 0; k < 3; ++k) points.push_back(mesh.soup.vertices_W[t[k]]);
    }
  }
  for (const auto& line : polylines)
    points.insert(points.end(), line.points_W.begin(), line.points_W.end());
  return points;
}

Eigen::AlignedBox3d ViewContent::bounds_W() const {
  Eigen::AlignedBox3d box;
  for (const auto& mesh : meshes) {
    for (const auto& t : mesh.soup.triangles) {
      for (int k = 0; k < 3; ++k) box.extend(mesh.soup.vertices_W[t[k]]);
    }
  }
  for (const auto& line : polylines) {
    for (const auto& p : line.points_W) box.extend(p);
  }
  return box;
}

Eigen::Vector3d worldPrimitiveColor(const WorldPrimitive& primitive) {
  if (primitive.status == Status::kRejected) return {0.85, 0.2, 0.2};
  const bool accepted = primitive.status == Status::kAccepted;
  if (std::holds_alternative<modeling::CylinderPrimitive>(primitive.primitive.shape)) {
    return accepted ? Eigen::Vector3d(0.93, 0.55, 0.16) : Eigen::Vector3d(0.98, 0.78, 0.52);
  }
  if (std::holds_alternative<modeling::PlanePrimitive>(primitive.primitive.shape)) {
    return accepted ? Eigen::Vector3d(0.30, 0.52, 0.80) : Eigen::Vector3d(0.62, 0.76, 0.93);
  }
  if (std::holds_alternative<modeling::SpherePrimitive>(primitive.primitive.shape)) {
    return accepted ? Eigen::Vector3d(0.62, 0.32, 0.78) : Eigen::Vector3d(0.82, 0.64, 0.92);
  }
  if (std::holds_alternative<modeling::BoxPrimitive>(primitive.primitive.shape)) {
    return accepted ? Eigen::Vector3d(0.25, 0.62, 0.35) : Eigen::Vector3d(0.58, 0.84, 0.62);
  }
  if (std::holds_alternative<modeling::TorusSegmentPrimitive>(primitive.primitive.shape)) {
    return accepted ? Eigen::Vector3d(0.85, 0.45, 0.15) : Eigen::Vector3d(0.95, 0.72, 0.55);
  }
  if (std::holds_alternative<modeling::ConePrimitive>(primitive.primitive.shape)) {
    return accepted ? Eigen::Vector3d(0.80, 0.30, 0.55) : Eigen::Vector3d(0.93, 0.66, 0.80);
  }
  return {0.6, 0.6, 0.6};
}

void addWorld(ViewContent& view, const WorldModel& world, const WorldStyle& style) {
  checkOpacity(style.opacity, "addWorld");
  std::unordered_map<std::string, const WorldPrimitive*> by_id;
  for (const auto& p : world.primitives) by_id.emplace(p.primitive.id, &p);
  std::vector<Solid> solids = worldSolids(world, style.solids);
  if (style.show_rejected) {
    // worldSolids never gives rejected primitives: ask for them as if accepted.
    WorldModel rejected;
    for (const auto& p : world.primitives) {
      if (p.status == Status::kRejected) {
        rejected.primitives.push_back(p);
        rejected.primitives.back().status = Status::kAccepted;
      }
    }
    const std::vector<Solid> extra = worldSolids(rejected, style.solids);
    solids.insert(solids.end(), extra.begin(), extra.end());
  }
  ColoredMesh mesh;
  mesh.soup = tessellate(solids, style.cylinder_segments);
  mesh.opacity = style.opacity;
  std::vector<Eigen::Vector3d> solid_rgb;
  for (const Solid& s : solids) {
    const auto it = by_id.find(s.id);
    ARTISAN_DEMAND(it != by_id.end());
    solid_rgb.push_back(worldPrimitiveColor(*it->second));
  }
  for (int si : mesh.soup.solid_index) mesh.triangle_rgb.push_back(solid_rgb[si]);
  view.meshes.push_back(std::move(mesh));
}

void addScene(ViewContent& view, const scenes::Scene& scene, double opacity,
              const SceneMeshParams& params) {
  checkOpacity(opacity, "addScene");
  ColoredMesh mesh;
  mesh.soup = tessellateScene(scene, params);
  mesh.opacity = opacity;
  for (int oi : mesh.soup.solid_index) {
    mesh.triangle_rgb.push_back(scene.objects[oi].material.color_rgb.cwiseMax(0.0).cwiseMin(1.0));
  }
  view.meshes.push_back(std::move(mesh));
}

void addSolids(ViewContent& view, const std::vector<Solid>& solids_W, const Eigen::Vector3d& rgb,
               double opacity, int cylinder_segments) {
  checkOpacity(opacity, "addSolids");
  ColoredMesh mesh;
  mesh.soup = tessellate(solids_W, cylinder_segments);
  mesh.opacity = opacity;
  mesh.triangle_rgb.assign(mesh.soup.triangles.size(), rgb.cwiseMax(0.0).cwiseMin(1.0));
  view.meshes.push_back(std::move(mesh));
}

void addCapsules(ViewContent& view, const std::vector<Capsule>& capsules_W,
                 const Eigen::Vector3d& rgb, double opacity, int segments) {
  checkOpacity(opacity, "addCapsules");
  // Display tessellation through the scene shapes: an open tube and two spheres per capsule.
  scenes::Scene shapes;
  for (const Capsule& c : capsules_W) {
    ARTISAN_THROW_UNLESS(c.radius_m > 0 && c.p_A_W.allFinite() && c.p_B_W.allFinite(),
                         "addCapsules: bad capsule of radius ", c.radius_m);
    for (const Eigen::Vector3d& p_W : {c.p_A_W, c.p_B_W}) {
      scenes::Object end;
      end.X_WO = Eigen::Translation3d(p_W);
      end.shape = scenes::Sphere{c.radius_m};
      shapes.objects.push_back(end);
    }
    const Eigen::Vector3d axis = c.p_B_W - c.p_A_W;
    if (axis.norm() > 1e-9) {
      scenes::Object tube;
      tube.X_WO = Eigen::Translation3d(0.5 * (c.p_A_W + c.p_B_W)) *
                  Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis);
      tube.shape = scenes::Cylinder{c.radius_m, axis.norm(), false};
      shapes.objects.push_back(tube);
    }
  }
  SceneMeshParams params;
  params.circle_segments = segments;
  ColoredMesh mesh;
  mesh.soup = tessellateScene(shapes, params);
  mesh.opacity = opacity;
  mesh.triangle_rgb.assign(mesh.soup.triangles.size(), rgb.cwiseMax(0.0).cwiseMin(1.0));
  view.meshes.push_back(std::move(mesh));
}

namespace {

template <typename Geometry, typename AddPose>
void addPath(ViewContent& view, const std::vector<Geometry>& poses,
             const std::vector<Eigen::Vector3d>& p_W_tool_trace, const PathStyle& style,
             const AddPose& add_pose) {
  ARTISAN_THROW_UNLESS(p_W_tool_trace.empty() || p_W_tool_trace.size() >= 2,
                       "addRobotPath: a tool trace needs at least 2 points, got ",
                       p_W_tool_trace.size());
  checkOpacity(style.intermediate_opacity, "addRobotPath");
  const std::size_t n = poses.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double t = n > 1 ? static_cast<double>(k) / static_cast<double>(n - 1) : 0.0;
    const bool end = k == 0 || k + 1 == n;
    add_pose(poses[k], lerp(style.start_rgb, style.end_rgb, t),
             end ? 1.0 : style.intermediate_opacity);
  }
  if (!p_W_tool_trace.empty()) {
    Polyline trace = style.tool_trace;
    trace.points_W = p_W_tool_trace;
    view.polylines.push_back(std::move(trace));
  }
}

}  // namespace

void addRobotPath(ViewContent& view, const std::vector<std::vector<Solid>>& link_solids_W,
                  const std::vector<Eigen::Vector3d>& p_W_tool_trace, const PathStyle& style) {
  addPath(view, link_solids_W, p_W_tool_trace, style,
          [&](const std::vector<Solid>& solids, const Eigen::Vector3d& rgb, double opacity) {
            addSolids(view, solids, rgb, opacity, style.segments);
          });
}

void addRobotPath(ViewContent& view, const std::vector<std::vector<Capsule>>& link_capsules_W,
                  const std::vector<Eigen::Vector3d>& p_W_tool_trace, const PathStyle& style) {
  addPath(view, link_capsules_W, p_W_tool_trace, style,
          [&](const std::vector<Capsule>& capsules, const Eigen::Vector3d& rgb, double opacity) {
            addCapsules(view, capsules, rgb, opacity, style.segments);
          });
}

std::array<std::uint8_t, 3> RgbImage::at(int x_px, int y_px) const {
  ARTISAN_THROW_UNLESS(x_px >= 0 && x_px < width_px && y_px >= 0 && y_px < height_px,
                       "RgbImage::at: pixel (", x_px, ", ", y_px, ") outside ", width_px, " x ",
                       height_px);
  const std::size_t i = 3 * (static_cast<std::size_t>(y_px) * width_px + x_px);
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

RgbImage render(const ViewContent& view, const RenderParams& params) {
  ARTISAN_THROW_UNLESS(params.width_px >= 1 && params.width_px <= 8192 && params.height_px >= 1 &&
                           params.height_px <= 8192,
                       "render: picture size must be in [1, 8192] each way, got ", params.width_px,
                       " x ", params.height_px);
  ARTISAN_THROW_UNLESS(params.supersampling >= 1 && params.supersampling <= 4,
                       "render: supersampling must be in [1, 4], got ", params.supersampling);
  ARTISAN_THROW_UNLESS(params.background_rgb.allFinite(), "render: non-finite background");
  for (const auto& mesh : view.meshes) {
    ARTISAN_THROW_UNLESS(mesh.triangle_rgb.size() == mesh.soup.triangles.size(),
                         "render: ", mesh.triangle_rgb.size(), " colours for ",
                         mesh.soup.triangles.size(), " triangles");
    checkOpacity(mesh.opacity, "render");
    for (const auto& t : mesh.soup.triangles) {
      ARTISAN_THROW_UNLESS(
          t.minCoeff() >= 0 && t.maxCoeff() < static_cast<int>(mesh.soup.vertices_W.size()),
          "render: triangle index out of range: [", t.transpose(), "]");
    }
  }
  for (const auto& line : view.polylines) {
    ARTISAN_THROW_UNLESS(line.width_px > 0, "render: polyline width_px must be > 0, got ",
                         line.width_px);
  }
  const Eigen::AlignedBox3d bounds = view.bounds_W();
  const double aspect = static_cast<double>(params.width_px) / params.height_px;
  Camera camera;
  if (params.camera) {
    camera = *params.camera;
  } else {
    ARTISAN_THROW_UNLESS(!bounds.isEmpty(),
                         "render: nothing to draw and no camera given to frame an empty view");
    camera = framingCamera(view.points_W(), aspect, params.default_vertical_fov_rad,
                           params.default_view);
  }
  const Eigen::Isometry3d X_WC = cameraPose(camera);
  const Eigen::Isometry3d X_CW = X_WC.inverse();

  // Near and far planes bracketing the content's depth (24-bit depth over that range).
  double near_m = 0.05, far_m = 100.0;
  if (!bounds.isEmpty()) {
    double min_depth = std::numeric_limits<double>::infinity(), max_depth = 0.0;
    for (int i = 0; i < 8; ++i) {
      const double depth =
          -(X_CW * bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i))).z();
      min_depth = std::min(min_depth, depth);
      max_depth = std::max(max_depth, depth);
    }
    far_m = std::max(1.02 * max_depth, 1e-3);
    near_m = std::max(0.98 * min_depth, 1e-4 * far_m);
  }

  const int ss = params.supersampling;
  const int w = params.width_px * ss, h = params.height_px * ss;
  OffscreenContext context(w, h);
  glViewport(0, 0, w, h);
  glClearColor(static_cast<float>(params.background_rgb.x()),
               static_cast<float>(params.background_rgb.y()),
               static_cast<float>(params.background_rgb.z()), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glShadeModel(GL_SMOOTH);

  // Projection: the same pinhole as projectToPixel (vertical fov, square pixels).
  const double f = 1.0 / std::tan(0.5 * camera.vertical_fov_rad);
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = f / aspect;
  P(1, 1) = f;
  P(2, 2) = (far_m + near_m) / (near_m - far_m);
  P(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  P(3, 2) = -1.0;
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(columnMajor(P).data());
  if (params.lighting) {
    setUpLights();
  } else {
    glDisable(GL_LIGHTING);
  }
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(columnMajor(X_CW.matrix()).data());

  // Opaque meshes first, then every translucent triangle far to near without depth writes.
  constexpr double kCreaseRad = 35.0 * std::numbers::pi / 180.0;
  TriangleArrays opaque;
  struct Translucent {
    double depth;
    const ColoredMesh* mesh;
    std::size_t triangle;
  };
  std::vector<Translucent> translucent;
  std::vector<std::vector<Eigen::Vector3f>> normals(view.meshes.size());
  for (std::size_t mi = 0; mi < view.meshes.size(); ++mi) {
    const ColoredMesh& mesh = view.meshes[mi];
    normals[mi] = cornerNormals(mesh.soup, kCreaseRad);
    for (std::size_t t = 0; t < mesh.soup.triangles.size(); ++t) {
      const Eigen::Vector3i& tri = mesh.soup.triangles[t];
      if (mesh.opacity >= 1.0) {
        for (int k = 0; k < 3; ++k) {
          opaque.add(mesh.soup.vertices_W[tri[k]], normals[mi][3 * t + k], mesh.triangle_rgb[t],
                     1.0);
        }
      } else {
        const Eigen::Vector3d centroid =
            (mesh.soup.vertices_W[tri[0]] + mesh.soup.vertices_W[tri[1]] +
             mesh.soup.vertices_W[tri[2]]) /
            3.0;
        translucent.push_back({-(X_CW * centroid).z(), &mesh, t});
      }
    }
  }
  opaque.draw();
  if (!translucent.empty()) {
    std::stable_sort(translucent.begin(), translucent.end(),
                     [](const Translucent& a, const Translucent& b) { return a.depth > b.depth; });
    TriangleArrays blended;
    for (const Translucent& tr : translucent) {
      const std::size_t mi = static_cast<std::size_t>(tr.mesh - view.meshes.data());
      const Eigen::Vector3i& tri = tr.mesh->soup.triangles[tr.triangle];
      for (int k = 0; k < 3; ++k) {
        blended.add(tr.mesh->soup.vertices_W[tri[k]], normals[mi][3 * tr.triangle + k],
                    tr.mesh->triangle_rgb[tr.triangle], tr.mesh->opacity);
      }
    }
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    blended.draw();
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  if (!view.polylines.empty()) {
    glDisable(GL_LIGHTING);
    for (const Polyline& line : view.polylines) {
      glColor3d(line.rgb.x(), line.rgb.y(), line.rgb.z());
      glLineWidth(static_cast<float>(line.width_px * ss));
      glBegin(GL_LINE_STRIP);
      for (const auto& p : line.points_W) glVertex3d(p.x(), p.y(), p.z());
      glEnd();
      if (line.mark_points) {
        glPointSize(static_cast<float>(2.5 * line.width_px * ss));
        glBegin(GL_POINTS);
        for (const auto& p : line.points_W) glVertex3d(p.x(), p.y(), p.z());
        glEnd();
      }
    }
  }
  glFinish();
  const GLenum error = glGetError();
  ARTISAN_THROW_UNLESS(error == GL_NO_ERROR, "render: OpenGL error ", error);

  // Average ss x ss blocks; OSMesa's row 0 is the bottom of the picture.
  RgbImage image;
  image.width_px = params.width_px;
  image.height_px = params.height_px;
  image.rgb.resize(static_cast<std::size_t>(image.width_px) * image.height_px * 3);
  const std::vector<GLubyte>& rgba = context.buffer();
  for (int y = 0; y < image.height_px; ++y) {
    for (int x = 0; x < image.width_px; ++x) {
      std::array<int, 3> sum{0, 0, 0};
      for (int dy = 0; dy < ss; ++dy) {
        const int gl_row = h - 1 - (y * ss + dy);
        for (int dx = 0; dx < ss; ++dx) {
          const std::size_t i = 4 * (static_cast<std::size_t>(gl_row) * w + (x * ss + dx));
          for (int c = 0; c < 3; ++c) sum[c] += rgba[i + c];
        }
      }
      const std::size_t o = 3 * (static_cast<std::size_t>(y) * image.width_px + x);
      for (int c = 0; c < 3; ++c) {
        image.rgb[o + c] = static_cast<std::uint8_t>((sum[c] + ss * ss / 2) / (ss * ss));
      }
    }
  }
  return image;
}

RgbImage sideBySide(const RgbImage& left, const RgbImage& right) {
  ARTISAN_THROW_UNLESS(left.height_px == right.height_px,
                       "sideBySide: heights differ: ", left.height_px, " and ", right.height_px);
  RgbImage out;
  out.width_px = left.width_px + right.width_px;
  out.height_px = left.height_px;
  out.rgb.reserve(static_cast<std::size_t>(out.width_px) * out.height_px * 3);
  for (int y = 0; y < out.height_px; ++y) {
    const auto row = [y](const RgbImage& im) {
      return im.rgb.begin() + 3 * static_cast<std::ptrdiff_t>(y) * im.width_px;
    };
    out.rgb.insert(out.rgb.end(), row(left), row(left) + 3 * left.width_px);
    out.rgb.insert(out.rgb.end(), row(right), row(right) + 3 * right.width_px);
  }
  return out;
}

void writePng(const RgbImage& image, const std::filesystem::path& path) {
  writePngRgb8(path, image.width_px, image.height_px, image.rgb);
}

}  // namespace artisan::twin
