/// Reading and writing scene files (docs/scene-format.md) with yaml-cpp.
#include "artisan/scenes/scene_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <sstream>

#include "artisan/common/error.h"
#include "internal/mesh_import.h"

namespace artisan::scenes {
namespace {

namespace fs = std::filesystem;

constexpr double kInch_m = 0.0254;
constexpr double kFoot_m = 0.3048;
/// Tolerance on |axis| - 1 for axis vectors written in files (they are typed by hand).
constexpr double kUnitAxisTol = 1e-6;

enum class Quantity { kLength, kAngle, kPlain };

struct RoleName {
  Role role;
  const char* name;
};
constexpr RoleName kRoleNames[] = {
    {Role::kStructure, "structure"}, {Role::kPipe, "pipe"},
    {Role::kTank, "tank"},           {Role::kPump, "pump"},
    {Role::kValve, "valve"},         {Role::kGrating, "grating"},
    {Role::kFloor, "floor"},         {Role::kControlBox, "control_box"},
    {Role::kOther, "other"},
};

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// Parser state: the file name for messages, the directory for meshes, named materials and the
/// names seen so far.
class Parser {
 public:
  Parser(std::string origin, fs::path directory)
      : origin_(std::move(origin)), directory_(std::move(directory)) {}

  Scene parse(const YAML::Node& root) {
    if (!root.IsMap()) fail(root, "a scene file must be a YAML mapping at top level");
    checkKeys(root, "the top level",
              {"format", "version", "name", "description", "materials", "objects", "sensor_poses"});
    const YAML::Node format = root["format"];
    if (!format) fail(root, "missing key 'format' (expected 'format: artisan-scene')");
    const std::string format_name = readString(format, "format");
    if (format_name != "artisan-scene")
      fail(format, "format is '" + format_name + "', expected 'artisan-scene'");
    const YAML::Node version = root["version"];
    if (!version) fail(root, "missing key 'version' (this artisan reads version 1)");
    const double v = readScalar(version, "version", Quantity::kPlain);
    if (v != std::floor(v) || v < 1) fail(version, "version must be a positive integer");
    if (v > kSceneFormatVersion)
      fail(version, artisan::internal::concat("scene format version ", v,
                                              " is newer than this artisan reads (version ",
                                              kSceneFormatVersion, "); update artisan"));
    Scene scene;
    if (root["name"]) scene.name = readString(root["name"], "name");
    if (root["description"]) scene.description = readString(root["description"], "description");
    if (const YAML::Node materials = root["materials"]) {
      if (!materials.IsMap()) fail(materials, "'materials' must be a mapping of name: material");
      for (const auto& entry : materials) {
        const std::string name = readString(entry.first, "materials key");
        materials_[name] = readMaterial(entry.second, "materials." + name);
      }
    }
    if (const YAML::Node objects = root["objects"]) {
      parseEntries(objects, Eigen::Isometry3d::Identity(), "", Role::kOther, Material{}, "objects",
                   scene.objects);
    }
    if (const YAML::Node poses = root["sensor_poses"]) {
      if (!poses.IsSequence()) fail(poses, "'sensor_poses' must be a list");
      std::set<std::string> names;
      for (std::size_t i = 0; i < poses.size(); ++i) {
        const std::string ctx = artisan::internal::concat("sensor_poses[", i, "]");
        SensorPose pose = readSensorPose(poses[i], ctx);
        if (!names.insert(pose.name).second)
          fail(poses[i], ctx + ": duplicate sensor pose name '" + pose.name + "'");
        scene.sensor_poses.push_back(std::move(pose));
      }
    }
    return scene;
  }

 private:
  [[noreturn]] void fail(const YAML::Node& node, const std::string& what) const {
    const YAML::Mark mark = node.Mark();
    if (mark.line >= 0)
      ARTISAN_THROW(origin_, ":", mark.line + 1, ":", mark.column + 1, ": ", what);
    ARTISAN_THROW(origin_, ": ", what);
  }

  void checkKeys(const YAML::Node& node, const std::string& ctx,
                 const std::vector<std::string>& allowed) const {
    if (!node.IsMap()) fail(node, ctx + " must be a mapping");
    for (const auto& entry : node) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        fail(entry.first,
             "unknown key '" + key + "' in " + ctx + " (allowed: " + joinNames(allowed) + ")");
    }
  }

  YAML::Node require(const YAML::Node& node, const std::string& key, const std::string& ctx) const {
    const YAML::Node value = node[key];
    if (!value) fail(node, ctx + ": missing key '" + key + "'");
    return value;
  }

  std::string readString(const YAML::Node& node, const std::string& ctx) const {
    if (!node.IsScalar()) fail(node, ctx + " must be a string");
    return node.Scalar();
  }

  bool readBool(const YAML::Node& node, const std::string& ctx) const {
    bool value = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value))
      fail(node,
           ctx + " must be true or false, got '" + (node.IsScalar() ? node.Scalar() : "?") + "'");
    return value;
  }

  /// A number, or for lengths {m|mm|cm|inch|ft: number}, for angles {rad|deg: number}.
  double readScalar(const YAML::Node& node, const std::string& ctx, Quantity quantity) const {
    double factor = 1.0;
    YAML::Node number = node;
    if (node.IsMap() && quantity != Quantity::kPlain) {
      if (node.size() != 1) fail(node, ctx + ": a unit mapping has exactly one key");
      const std::string unit = node.begin()->first.Scalar();
      static const std::map<std::string, double> kLength{
          {"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"inch", kInch_m}, {"ft", kFoot_m}};
      static const std::map<std::string, double> kAngle{{"rad", 1.0},
                                                        {"deg", std::numbers::pi / 180.0}};
      const auto& units = quantity == Quantity::kLength ? kLength : kAngle;
      const auto it = units.find(unit);
      if (it == units.end())
        fail(node.begin()->first,
             ctx + ": unknown unit '" + unit + "' (use " +
                 (quantity == Quantity::kLength ? "m, cm, mm, inch or ft" : "rad or deg") + ")");
      factor = it->second;
      number = node.begin()->second;
    }
    double value = 0.0;
    if (!number.IsScalar() || !YAML::convert<double>::decode(number, value)) {
      fail(number, ctx + " must be a number" +
                       (quantity == Quantity::kLength ? " (metres) or {inch: n}" : "") + ", got '" +
                       (number.IsScalar() ? number.Scalar() : "a collection") + "'");
    }
    if (!std::isfinite(value)) fail(number, ctx + " must be finite, got " + number.Scalar());
    return value * factor;
  }

  double readPositiveLength(const YAML::Node& parent, const std::string& key,
                            const std::string& ctx) const {
    const YAML::Node node = require(parent, key, ctx);
    const double value = readScalar(node, ctx + "." + key, Quantity::kLength);
    if (!(value > 0.0))
      fail(node, artisan::internal::concat(ctx, ".", key, " must be > 0, got ", value, " m"));
    return value;
  }

  template <int N>
  Eigen::Matrix<double, N, 1> readVector(const YAML::Node& node, const std::string& ctx,
                                         Quantity quantity) const {
    if (!node.IsSequence() || node.size() != N)
      fail(node, artisan::internal::concat(ctx, " must be a list of ", N, " numbers"));
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i)
      v[i] = readScalar(node[static_cast<std::size_t>(i)],
                        artisan::internal::concat(ctx, "[", i, "]"), quantity);
    return v;
  }

  Material readMaterial(const YAML::Node& node, const std::string& ctx) const {
    if (node.IsScalar()) {
      const auto it = materials_.find(node.Scalar());
      if (it == materials_.end()) {
        std::vector<std::string> names;
        for (const auto& [name, m] : materials_) names.push_back(name);
        fail(node, ctx + ": unknown material '" + node.Scalar() + "' (defined: " +
                       (names.empty() ? std::string("none") : joinNames(names)) + ")");
      }
      return it->second;
    }
    checkKeys(node, ctx, {"albedo", "color"});
    Material m;
    if (const YAML::Node albedo = node["albedo"]) {
      m.albedo = readScalar(albedo, ctx + ".albedo", Quantity::kPlain);
      if (m.albedo < 0.0 || m.albedo > 1.0)
        fail(albedo, artisan::internal::concat(ctx, ".albedo must be in [0, 1], got ", m.albedo));
    }
    if (const YAML::Node color = node["color"]) {
      m.color_rgb = readVector<3>(color, ctx + ".color", Quantity::kPlain);
      if (m.color_rgb.minCoeff() < 0.0 || m.color_rgb.maxCoeff() > 1.0)
        fail(color, ctx + ".color channels must be in [0, 1]");
    }
    return m;
  }

  Eigen::Vector3d readUnitAxis(const YAML::Node& node, const std::string& ctx) const {
    const Eigen::Vector3d axis = readVector<3>(node, ctx, Quantity::kPlain);
    if (axis.norm() == 0.0) fail(node, ctx + " is the zero vector");
    if (std::abs(axis.norm() - 1.0) > kUnitAxisTol)
      fail(node, artisan::internal::concat(ctx, " must be a unit vector, |axis| = ", axis.norm()));
    return axis.normalized();
  }

  /// {xyz, rpy | z_axis | look_at (sensors only)}.
  Eigen::Isometry3d readPose(const YAML::Node& node, const std::string& ctx,
                             bool allow_look_at) const {
    std::vector<std::string> keys{"xyz", "rpy", "z_axis"};
    if (allow_look_at) keys.push_back("look_at");
    checkKeys(node, ctx, keys);
    return poseFromKeys(node, ctx, allow_look_at);
  }

  Eigen::Isometry3d poseFromKeys(const YAML::Node& node, const std::string& ctx,
                                 bool allow_look_at) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    if (const YAML::Node xyz = node["xyz"])
      X.translation() = readVector<3>(xyz, ctx + ".xyz", Quantity::kLength);
    int orientations = 0;
    if (const YAML::Node rpy = node["rpy"]) {
      ++orientations;
      X.linear() = rotationFromRpy(readVector<3>(rpy, ctx + ".rpy", Quantity::kAngle));
    }
    if (const YAML::Node z_axis = node["z_axis"]) {
      ++orientations;
      const Eigen::Vector3d axis = readUnitAxis(z_axis, ctx + ".z_axis");
      X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis)
                       .normalized()
                       .toRotationMatrix();
    }
    if (allow_look_at) {
      if (const YAML::Node look_at = node["look_at"]) {
        ++orientations;
        const Eigen::Vector3d target = readVector<3>(look_at, ctx + ".look_at", Quantity::kLength);
        try {
          X = lookAt(X.translation(), target);
        } catch (const Error& e) {
          fail(look_at, ctx + ".look_at: " + e.what());
        }
      }
    }
    if (orientations > 1)
      fail(node, ctx + ": give at most one of rpy, z_axis" + (allow_look_at ? ", look_at" : ""));
    return X;
  }

  SensorPose readSensorPose(const YAML::Node& node, const std::string& ctx) const {
    checkKeys(node, ctx, {"name", "xyz", "rpy", "look_at"});
    SensorPose pose;
    pose.name = readString(require(node, "name", ctx), ctx + ".name");
    if (pose.name.empty()) fail(node, ctx + ": empty sensor pose name");
    require(node, "xyz", ctx + " '" + pose.name + "'");
    pose.X_WS = poseFromKeys(node, ctx + " '" + pose.name + "'", true);
    return pose;
  }

  Shape readShape(const YAML::Node& node, const std::string& ctx) const {
    if (!node.IsMap()) fail(node, ctx + " must be a mapping with a 'type'");
    const std::string type = readString(require(node, "type", ctx), ctx + ".type");
    if (type == "plane_patch") {
      checkKeys(node, ctx + " (plane_patch)", {"type", "size"});
      const Eigen::Vector2d size =
          readVector<2>(require(node, "size", ctx), ctx + ".size", Quantity::kLength);
      if (!(size.minCoeff() > 0.0)) fail(node["size"], ctx + ".size must be > 0");
      return PlanePatch{0.5 * size};
    }
    if (type == "box") {
      checkKeys(node, ctx + " (box)", {"type", "size"});
      const Eigen::Vector3d size =
          readVector<3>(require(node, "size", ctx), ctx + ".size", Quantity::kLength);
      if (!(size.minCoeff() > 0.0)) fail(node["size"], ctx + ".size must be > 0");
      return Box{0.5 * size};
    }
    if (type == "cylinder") {
      checkKeys(node, ctx + " (cylinder)", {"type", "radius", "length", "capped"});
      Cylinder c;
      c.radius_m = readPositiveLength(node, "radius", ctx);
      c.length_m = readPositiveLength(node, "length", ctx);
      if (node["capped"]) c.capped = readBool(node["capped"], ctx + ".capped");
      return c;
    }
    if (type == "sphere") {
      checkKeys(node, ctx + " (sphere)", {"type", "radius"});
      return Sphere{readPositiveLength(node, "radius", ctx)};
    }
    if (type == "cone") {
      checkKeys(node, ctx + " (cone)", {"type", "radius_bottom", "radius_top", "length"});
      Cone c;
      for (const auto& [key, field] : {std::pair{"radius_bottom", &c.radius_bottom_m},
                                       std::pair{"radius_top", &c.radius_top_m}}) {
        const YAML::Node r = require(node, key, ctx);
        *field = readScalar(r, ctx + "." + key, Quantity::kLength);
        if (*field < 0.0)
          fail(r, artisan::internal::concat(ctx, ".", key, " must be >= 0, got ", *field, " m"));
      }
      if (c.radius_bottom_m == 0.0 && c.radius_top_m == 0.0)
        fail(node, ctx + ": radius_bottom and radius_top cannot both be 0");
      c.length_m = readPositiveLength(node, "length", ctx);
      return c;
    }
    if (type == "torus_segment") {
      checkKeys(node, ctx + " (torus_segment)", {"type", "major_radius", "minor_radius", "sweep"});
      TorusSegment t;
      t.major_radius_m = readPositiveLength(node, "major_radius", ctx);
      t.minor_radius_m = readPositiveLength(node, "minor_radius", ctx);
      if (!(t.minor_radius_m < t.major_radius_m))
        fail(node["minor_radius"],
             artisan::internal::concat(ctx, ": minor_radius (", t.minor_radius_m,
                                       " m) must be < major_radius (", t.major_radius_m, " m)"));
      const YAML::Node sweep = require(node, "sweep", ctx);
      t.sweep_rad = readScalar(sweep, ctx + ".sweep", Quantity::kAngle);
      if (!(t.sweep_rad > 0.0 && t.sweep_rad <= 2.0 * std::numbers::pi + 1e-12))
        fail(sweep,
             artisan::internal::concat(ctx, ".sweep must be in (0, 2 pi] rad, got ", t.sweep_rad));
      return t;
    }
    if (type == "mesh") {
      checkKeys(node, ctx + " (mesh)", {"type", "path", "scale"});
      const YAML::Node path_node = require(node, "path", ctx);
      const fs::path relative = readString(path_node, ctx + ".path");
      Eigen::Vector3d scale = Eigen::Vector3d::Ones();
      if (const YAML::Node s = node["scale"]) {
        scale = s.IsSequence()
                    ? readVector<3>(s, ctx + ".scale", Quantity::kPlain)
                    : Eigen::Vector3d::Constant(readScalar(s, ctx + ".scale", Quantity::kPlain));
        if (!(scale.minCoeff() > 0.0)) fail(s, ctx + ".scale must be > 0");
      }
      const fs::path file = relative.is_absolute() ? relative : directory_ / relative;
      if (!fs::is_regular_file(file))
        fail(path_node, ctx + ".path: mesh file '" + file.string() + "' does not exist");
      try {
        TriangleMesh mesh = internal::importMesh(fs::absolute(file).lexically_normal(), scale);
        return mesh;
      } catch (const Error& e) {
        fail(path_node, ctx + ".path: " + e.what());
      }
    }
    fail(node["type"], ctx + ": unknown shape type '" + type +
                           "' (plane_patch, box, cylinder, sphere, cone, torus_segment, mesh)");
  }

  Role readRole(const YAML::Node& node, const std::string& ctx) const {
    try {
      return roleFromString(readString(node, ctx));
    } catch (const Error& e) {
      fail(node, ctx + ": " + e.what());
    }
  }

  void parseEntries(const YAML::Node& list, const Eigen::Isometry3d& X_WG,
                    const std::string& group_path, Role role, const Material& material,
                    const std::string& ctx, std::vector<Object>& out) {
    if (!list.IsSequence()) fail(list, ctx + " must be a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node entry = list[i];
      const std::string entry_ctx = artisan::internal::concat(ctx, "[", i, "]");
      if (!entry.IsMap()) fail(entry, entry_ctx + " must be a mapping (an object or a group)");
      if (entry["group"]) {
        checkKeys(entry, entry_ctx + " (group)", {"group", "pose", "role", "material", "objects"});
        const std::string name = readString(entry["group"], entry_ctx + ".group");
        if (name.empty() || name.find('/') != std::string::npos)
          fail(entry["group"], entry_ctx + ": group name must be non-empty without '/'");
        const std::string path = group_path.empty() ? name : group_path + "/" + name;
        const Eigen::Isometry3d X_WH =
            entry["pose"] ? X_WG * readPose(entry["pose"], entry_ctx + ".pose", false) : X_WG;
        const Role group_role = entry["role"] ? readRole(entry["role"], entry_ctx + ".role") : role;
        const Material group_material =
            entry["material"] ? readMaterial(entry["material"], entry_ctx + ".material") : material;
        if (entry["objects"])
          parseEntries(entry["objects"], X_WH, path, group_role, group_material,
                       "group '" + path + "' objects", out);
        continue;
      }
      checkKeys(entry, entry_ctx, {"name", "role", "material", "pose", "shape"});
      Object object;
      object.name = readString(require(entry, "name", entry_ctx), entry_ctx + ".name");
      if (object.name.empty()) fail(entry["name"], entry_ctx + ": empty object name");
      const std::string octx = "object '" + object.name + "'";
      if (!names_.insert(object.name).second)
        fail(entry["name"], "duplicate object name '" + object.name + "'");
      object.group = group_path;
      object.role = entry["role"] ? readRole(entry["role"], octx + ".role") : role;
      object.material =
          entry["material"] ? readMaterial(entry["material"], octx + ".material") : material;
      object.X_WO = entry["pose"] ? X_WG * readPose(entry["pose"], octx + ".pose", false) : X_WG;
      object.shape = readShape(require(entry, "shape", octx), octx + ".shape");
      out.push_back(std::move(object));
    }
  }

  std::string origin_;
  fs::path directory_;
  std::map<std::string, Material> materials_;
  std::set<std::string> names_;
};

// ---------------------------------------------------------------------------------------------
// Writing.

/// Shortest text that reads back as the same double.
std::string number(double v) {
  if (v == 0.0) return "0";  // also -0
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

void emitVector(YAML::Emitter& out, const Eigen::VectorXd& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) out << number(v[i]);
  out << YAML::EndSeq;
}

void emitPose(YAML::Emitter& out, const Eigen::Isometry3d& X) {
  out << YAML::Key << "xyz" << YAML::Value;
  emitVector(out, X.translation());
  if (!X.linear().isIdentity(0.0)) {
    out << YAML::Key << "rpy" << YAML::Value;
    emitVector(out, rpyFromRotation(X.linear()));
  }
}

struct ShapeEmitter {
  YAML::Emitter& out;
  const fs::path& directory;
  void key(const char* k, double v) { out << YAML::Key << k << YAML::Value << number(v); }
  void operator()(const PlanePatch& s) {
    out << YAML::Key << "type" << YAML::Value << "plane_patch" << YAML::Key << "size"
        << YAML::Value;
    emitVector(out, 2.0 * s.half_size_m);
  }
  void operator()(const Box& s) {
    out << YAML::Key << "type" << YAML::Value << "box" << YAML::Key << "size" << YAML::Value;
    emitVector(out, 2.0 * s.half_size_m);
  }
  void operator()(const Cylinder& s) {
    out << YAML::Key << "type" << YAML::Value << "cylinder";
    key("radius", s.radius_m);
    key("length", s.length_m);
    if (!s.capped) out << YAML::Key << "capped" << YAML::Value << false;
  }
  void operator()(const Sphere& s) {
    out << YAML::Key << "type" << YAML::Value << "sphere";
    key("radius", s.radius_m);
  }
  void operator()(const Cone& s) {
    out << YAML::Key << "type" << YAML::Value << "cone";
    key("radius_bottom", s.radius_bottom_m);
    key("radius_top", s.radius_top_m);
    key("length", s.length_m);
  }
  void operator()(const TorusSegment& s) {
    out << YAML::Key << "type" << YAML::Value << "torus_segment";
    key("major_radius", s.major_radius_m);
    key("minor_radius", s.minor_radius_m);
    key("sweep", s.sweep_rad);
  }
  void operator()(const TriangleMesh& s) {
    ARTISAN_THROW_UNLESS(!s.path.empty(),
                         "saveScene: a triangle mesh without a source path "
                         "cannot be written (scene files reference mesh files)");
    fs::path file = s.path;
    std::error_code ec;
    const fs::path rel = fs::relative(fs::absolute(file), fs::absolute(directory), ec);
    out << YAML::Key << "type" << YAML::Value << "mesh" << YAML::Key << "path" << YAML::Value
        << (ec || rel.empty() ? file.string() : rel.generic_string());
    if (s.scale != Eigen::Vector3d::Ones()) {
      out << YAML::Key << "scale" << YAML::Value;
      emitVector(out, s.scale);
    }
  }
};

void emitMaterial(YAML::Emitter& out, const Material& m) {
  out << YAML::Flow << YAML::BeginMap << YAML::Key << "albedo" << YAML::Value << number(m.albedo)
      << YAML::Key << "color" << YAML::Value;
  emitVector(out, m.color_rgb);
  out << YAML::EndMap;
}

void emitObject(YAML::Emitter& out, const Object& o, const fs::path& directory) {
  out << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << o.name;
  out << YAML::Key << "role" << YAML::Value << toString(o.role);
  out << YAML::Key << "material" << YAML::Value;
  emitMaterial(out, o.material);
  out << YAML::Key << "pose" << YAML::Value << YAML::Flow << YAML::BeginMap;
  emitPose(out, o.X_WO);
  out << YAML::EndMap;
  out << YAML::Key << "shape" << YAML::Value << YAML::Flow << YAML::BeginMap;
  std::visit(ShapeEmitter{out, directory}, o.shape);
  out << YAML::EndMap << YAML::EndMap;
}

/// Groups rebuilt from the objects' group paths, in order of first appearance.
struct GroupTree {
  std::string name;
  std::vector<int> objects;  ///< object indices, or -1 - k for child group k, in order
  std::vector<std::unique_ptr<GroupTree>> children;
  GroupTree& child(const std::string& child_name) {
    for (auto& c : children)
      if (c->name == child_name) return *c;
    children.push_back(std::make_unique<GroupTree>());
    children.back()->name = child_name;
    objects.push_back(-1 - static_cast<int>(children.size() - 1));
    return *children.back();
  }
};

void emitGroupContents(YAML::Emitter& out, const GroupTree& tree, const Scene& scene,
                       const fs::path& directory) {
  out << YAML::BeginSeq;
  for (int entry : tree.objects) {
    if (entry >= 0) {
      emitObject(out, scene.objects[static_cast<std::size_t>(entry)], directory);
      continue;
    }
    const GroupTree& child = *tree.children[static_cast<std::size_t>(-1 - entry)];
    out << YAML::BeginMap << YAML::Key << "group" << YAML::Value << child.name << YAML::Key
        << "objects" << YAML::Value;
    emitGroupContents(out, child, scene, directory);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

}  // namespace

std::string toString(Role role) {
  for (const RoleName& r : kRoleNames)
    if (r.role == role) return r.name;
  ARTISAN_DEMAND(false);
  return {};
}

Role roleFromString(const std::string& name) {
  std::vector<std::string> names;
  for (const RoleName& r : kRoleNames) {
    if (name == r.name) return r.role;
    names.emplace_back(r.name);
  }
  ARTISAN_THROW("unknown role '", name, "' (", joinNames(names), ")");
}

std::string shapeTypeName(const Shape& shape) {
  static const char* kNames[] = {"plane_patch", "box",           "cylinder", "sphere",
                                 "cone",        "torus_segment", "mesh"};
  return kNames[shape.index()];
}

Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy_rad) {
  return (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R) {
  const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cos_pitch);
  if (cos_pitch < 1e-12) {  // gimbal lock: roll folded into yaw
    return {0.0, pitch, std::atan2(-R(0, 1), R(1, 1))};
  }
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

Eigen::Isometry3d lookAt(const Eigen::Vector3d& p_WS, const Eigen::Vector3d& p_W_target) {
  const Eigen::Vector3d view = p_W_target - p_WS;
  ARTISAN_THROW_UNLESS(view.norm() > 1e-9, "lookAt: the target coincides with the sensor at [",
                       p_WS.transpose(), "]");
  const Eigen::Vector3d x = view.normalized();
  const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(x);
  ARTISAN_THROW_UNLESS(left.norm() > 1e-9,
                       "lookAt: the view direction is vertical, so 'left' is undefined");
  const Eigen::Vector3d y = left.normalized();
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.linear().col(0) = x;
  X_WS.linear().col(1) = y;
  X_WS.linear().col(2) = x.cross(y);
  X_WS.translation() = p_WS;
  return X_WS;
}

const SensorPose& findSensorPose(const Scene& scene, const std::string& name) {
  ARTISAN_THROW_UNLESS(!scene.sensor_poses.empty(), "scene '", scene.name, "' has no sensor poses");
  if (name.empty()) return scene.sensor_poses.front();
  std::vector<std::string> names;
  for (const SensorPose& pose : scene.sensor_poses) {
    if (pose.name == name) return pose;
    names.push_back(pose.name);
  }
  ARTISAN_THROW("scene '", scene.name, "' has no sensor pose '", name, "' (it has ",
                joinNames(names), ")");
}

Scene parseScene(const std::string& yaml_text, const std::filesystem::path& origin,
                 const SceneLimits& limits) {
  ARTISAN_THROW_UNLESS(yaml_text.size() <= limits.max_file_bytes, origin.string(), ": scene of ",
                       yaml_text.size(), " bytes is over the limit of ", limits.max_file_bytes,
                       " bytes");
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    ARTISAN_THROW(origin.string(), ":", e.mark.line + 1, ":", e.mark.column + 1,
                  ": YAML syntax error: ", e.msg);
  }
  Parser parser(origin.string(), origin.parent_path());
  Scene scene;
  try {
    scene = parser.parse(root);
  } catch (const YAML::Exception& e) {
    ARTISAN_THROW(origin.string(), ":", e.mark.line + 1, ":", e.mark.column + 1, ": ", e.msg);
  }
  ARTISAN_THROW_UNLESS(scene.objects.size() <= limits.max_objects, origin.string(), ": ",
                       scene.objects.size(), " objects, over the limit of ", limits.max_objects);
  std::size_t triangles = 0;
  for (const Object& object : scene.objects) {
    if (const auto* mesh = std::get_if<TriangleMesh>(&object.shape))
      triangles += mesh->triangles.size();
  }
  ARTISAN_THROW_UNLESS(triangles <= limits.max_mesh_triangles, origin.string(), ": ", triangles,
                       " mesh triangles, over the limit of ", limits.max_mesh_triangles);
  return scene;
}

Scene loadScene(const std::filesystem::path& path, const SceneLimits& limits) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  ARTISAN_THROW_UNLESS(ec || size <= limits.max_file_bytes, path.string(), ": scene file of ", size,
                       " bytes is over the limit of ", limits.max_file_bytes, " bytes");
  std::ifstream in(path);
  ARTISAN_THROW_UNLESS(in.good(), path.string(), ": cannot open the scene file");
  std::ostringstream text;
  text << in.rdbuf();
  return parseScene(text.str(), path, limits);
}

std::string sceneToYaml(const Scene& scene, const std::filesystem::path& directory) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << "artisan-scene";
  out << YAML::Key << "version" << YAML::Value << kSceneFormatVersion;
  out << YAML::Key << "name" << YAML::Value << scene.name;
  if (!scene.description.empty())
    out << YAML::Key << "description" << YAML::Value << scene.description;
  out << YAML::Key << "sensor_poses" << YAML::Value << YAML::BeginSeq;
  for (const SensorPose& pose : scene.sensor_poses) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << pose.name;
    emitPose(out, pose.X_WS);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  GroupTree root;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    GroupTree* node = &root;
    const std::string& path = scene.objects[i].group;
    std::size_t start = 0;
    while (start < path.size()) {
      const std::size_t slash = std::min(path.find('/', start), path.size());
      node = &node->child(path.substr(start, slash - start));
      start = slash + 1;
    }
    node->objects.push_back(static_cast<int>(i));
  }
  out << YAML::Key << "objects" << YAML::Value;
  emitGroupContents(out, root, scene, directory);
  out << YAML::EndMap;
  ARTISAN_DEMAND(out.good());
  return std::string(out.c_str()) + "\n";
}

void saveScene(const Scene& scene, const std::filesystem::path& path) {
  const fs::path directory = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const std::string text = sceneToYaml(scene, directory);
  const fs::path temp = fs::path(path.string() + ".tmp");
  {
    std::ofstream out(temp, std::ios::trunc);
    ARTISAN_THROW_UNLESS(out.good(), temp.string(), ": cannot write the scene file");
    out << "# Artisan scene file, format described in docs/scene-format.md\n" << text;
    out.close();
    ARTISAN_THROW_UNLESS(!out.fail(), temp.string(), ": writing the scene file failed");
  }
  std::error_code ec;
  fs::rename(temp, path, ec);
  ARTISAN_THROW_UNLESS(!ec, path.string(),
                       ": cannot rename the written scene file into place: ", ec.message());
}

std::vector<BundledScene> bundledScenes(const std::filesystem::path& source_dir) {
  std::vector<BundledScene> out;
  const fs::path root = source_dir / "scenes";
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  for (const auto& dir : fs::directory_iterator(root)) {
    if (!dir.is_directory() || dir.path().filename() == "include" || dir.path().filename() == "src")
      continue;
    for (const auto& file : fs::directory_iterator(dir.path())) {
      if (file.is_regular_file() && file.path().extension() == ".yaml")
        out.push_back({file.path().stem().string(), file.path()});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const BundledScene& a, const BundledScene& b) { return a.name < b.name; });
  return out;
}

std::filesystem::path resolveScene(const std::string& name_or_path,
                                   const std::filesystem::path& source_dir) {
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return name_or_path;
  std::vector<std::string> names;
  for (const BundledScene& scene : bundledScenes(source_dir)) {
    if (scene.name == name_or_path) return scene.path;
    names.push_back(scene.name);
  }
  ARTISAN_THROW("unknown scene '", name_or_path,
                "': not a scene file, and no bundled scene of that name (bundled: ",
                names.empty() ? std::string("none") : joinNames(names), ")");
}

}  // namespace artisan::scenes
