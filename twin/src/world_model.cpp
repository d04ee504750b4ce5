#include "artisan/twin/world_model.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "artisan/common/atomic_file.h"
#include "artisan/common/error.h"

namespace artisan::twin {
namespace {

using modeling::BoxPrimitive;
using modeling::ConePrimitive;
using modeling::CylinderPrimitive;
using modeling::PlanePrimitive;
using modeling::Primitive;
using modeling::QuadricPrimitive;
using modeling::SpherePrimitive;
using modeling::TorusSegmentPrimitive;
using nlohmann::json;

constexpr const char* kFormat = "artisan-world";

/// A short description of a JSON value for error messages: scalars as text (strings cut at 80
/// characters), containers by kind and size. Never json::dump() of a container: a hostile file
/// can nest arrays 10^5 deep (dump recurses) or hold megabytes (the message must stay one line).
std::string brief(const json& value) {
  if (value.is_array()) return "an array of " + std::to_string(value.size());
  if (value.is_object()) return "an object of " + std::to_string(value.size()) + " keys";
  if (value.is_string()) {
    const std::string& text = value.get_ref<const std::string&>();
    if (text.size() > 80)
      return json(text.substr(0, 80)).dump(-1, ' ', false, json::error_handler_t::replace) + "...";
  }
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

/// NaN sigmas are "unknown": written as null, read back as NaN.
json maybe(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json toJson(const WorldPrimitive& wp) {
  const Primitive& p = wp.primitive;
  json j;
  j["id"] = p.id;
  if (const auto* cyl = std::get_if<CylinderPrimitive>(&p.shape)) {
    j["type"] = "cylinder";
    j["radius"] = cyl->radius_m;
    j["radius_quadric"] = maybe(cyl->radius_quadric_m);
    j["axis"] = {{"point", vec3(cyl->axis_point_F)}, {"direction", vec3(cyl->axis_direction_F)}};
    j["extent"] = json::array({cyl->extent_min_m, cyl->extent_max_m});
  } else if (const auto* plane = std::get_if<PlanePrimitive>(&p.shape)) {
    j["type"] = "plane";
    j["normal"] = vec3(plane->normal_F);
    j["offset"] = plane->offset_m;
    json boundary = json::array();
    for (const auto& q : plane->boundary_F) boundary.push_back(vec3(q));
    j["boundary"] = boundary;
  } else if (const auto* sphere = std::get_if<SpherePrimitive>(&p.shape)) {
    j["type"] = "sphere";
    j["center"] = vec3(sphere->center_F);
    j["radius"] = sphere->radius_m;
  } else if (const auto* box = std::get_if<BoxPrimitive>(&p.shape)) {
    j["type"] = "box";
    j["center"] = vec3(box->X_FB.translation());
    const Eigen::Quaterniond q(box->X_FB.linear());
    j["orientation"] = json::array({q.w(), q.x(), q.y(), q.z()});
    j["size"] = vec3(box->size_m);
    j["faces"] = box->face_ids;
    j["face_regions"] = box->face_regions;
  } else if (const auto* torus = std::get_if<TorusSegmentPrimitive>(&p.shape)) {
    j["type"] = "torus_segment";
    j["center"] = vec3(torus->X_FT.translation());
    const Eigen::Quaterniond q(torus->X_FT.linear());
    j["orientation"] = json::array({q.w(), q.x(), q.y(), q.z()});
    j["major_radius"] = torus->major_radius_m;
    j["minor_radius"] = torus->minor_radius_m;
    j["sweep"] = torus->sweep_rad;
    j["joins"] = torus->joins;
  } else if (const auto* cone = std::get_if<ConePrimitive>(&p.shape)) {
    j["type"] = "cone";
    j["axis"] = {{"point", vec3(cone->axis_point_F)}, {"direction", vec3(cone->axis_direction_F)}};
    j["extent"] = json::array({cone->extent_min_m, cone->extent_max_m});
    j["radii"] = json::array({cone->radius_min_end_m, cone->radius_max_end_m});
  } else {
    const auto& quadric = std::get<QuadricPrimitive>(p.shape);
    j["type"] = "quadric";
    j["coefficients"] =
        std::vector<double>(quadric.coefficients.data(), quadric.coefficients.data() + 10);
  }
  j["fit_rms"] = p.fit_rms_m;
  j["points"] = p.point_count;
  j["status"] = toString(wp.status);
  j["sigma"] = {{"radius", maybe(p.sigma_radius_m)},
                {"axis_deg", maybe(p.sigma_axis_rad * 180.0 / M_PI)},
                {"position", maybe(p.sigma_position_m)}};
  j["source"] = {{"scans", wp.source_scans}, {"region", p.region}};
  return j;
}

/// Reads JSON fields with errors that name the file and the JSON path of the bad value.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    ARTISAN_THROW(file_, ": ", where, ": ", what);
  }
  const json& field(const json& object, const std::string& key, const std::string& where) const {
    if (!object.is_object()) fail(where, "expected an object");
    auto it = object.find(key);
    if (it == object.end()) fail(where, "missing key '" + key + "'");
    return *it;
  }
  double number(const json& value, const std::string& where) const {
    if (!value.is_number()) fail(where, "expected a number, got " + brief(value));
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(where, "value is not finite");
    return x;
  }
  double optionalNumber(const json& object, const std::string& key,
                        const std::string& where) const {
    auto it = object.find(key);
    if (it == object.end() || it->is_null()) return std::nan("");
    return number(*it, where + "." + key);
  }
  Eigen::Vector3d vector3(const json& value, const std::string& where) const {
    if (!value.is_array() || value.size() != 3) {
      fail(where, "expected [x, y, z], got " + brief(value));
    }
    return {number(value[0], where + "[0]"), number(value[1], where + "[1]"),
            number(value[2], where + "[2]")};
  }
  Eigen::Vector3d unitVector(const json& value, const std::string& where) const {
    Eigen::Vector3d v = vector3(value, where);
    const double norm = v.norm();
    if (std::abs(norm - 1.0) > 1e-3) {
      std::ostringstream msg;
      msg << "expected a unit vector, got norm " << norm;
      fail(where, msg.str());
    }
    return v / norm;
  }
  /// A unit quaternion [w, x, y, z] (norm within 1e-3 of 1) as a rotation matrix.
  Eigen::Matrix3d rotation(const json& value, const std::string& where) const {
    if (!value.is_array() || value.size() != 4) {
      fail(where, "expected a quaternion [w, x, y, z], got " + brief(value));
    }
    Eigen::Quaterniond q;
    q.w() = number(value[0], where + "[0]");
    q.x() = number(value[1], where + "[1]");
    q.y() = number(value[2], where + "[2]");
    q.z() = number(value[3], where + "[3]");
    if (std::abs(q.norm() - 1.0) > 1e-3) {
      std::ostringstream msg;
      msg << "expected a unit quaternion, got norm " << q.norm();
      fail(where, msg.str());
    }
    return q.normalized().toRotationMatrix();
  }
  void onlyKeys(const json& object, std::initializer_list<const char*> keys,
                const std::string& where) const {
    for (auto it = object.begin(); it != object.end(); ++it) {
      bool known = false;
      for (const char* k : keys) known = known || it.key() == k;
      if (!known) fail(where, "unknown key '" + it.key() + "'");
    }
  }

 private:
  std::string file_;
};

WorldPrimitive fromJson(const Reader& r, const json& j, const std::string& where) {
  WorldPrimitive wp;
  Primitive& p = wp.primitive;
  const json& id = r.field(j, "id", where);
  if (!id.is_string() || id.get<std::string>().empty()) r.fail(where + ".id", "expected a name");
  p.id = id.get<std::string>();
  const json& type = r.field(j, "type", where);
  const std::string kind = type.is_string() ? type.get<std::string>() : brief(type);
  if (kind == "cylinder") {
    r.onlyKeys(j,
               {"id", "type", "radius", "radius_quadric", "axis", "extent", "fit_rms", "points",
                "status", "sigma", "source"},
               where);
    CylinderPrimitive cyl;
    cyl.radius_m = r.number(r.field(j, "radius", where), where + ".radius");
    if (cyl.radius_m <= 0) r.fail(where + ".radius", "radius must be > 0");
    cyl.radius_quadric_m = r.optionalNumber(j, "radius_quadric", where);
    const json& axis = r.field(j, "axis", where);
    cyl.axis_point_F = r.vector3(r.field(axis, "point", where + ".axis"), where + ".axis.point");
    cyl.axis_direction_F =
        r.unitVector(r.field(axis, "direction", where + ".axis"), where + ".axis.direction");
    const json& extent = r.field(j, "extent", where);
    if (!extent.is_array() || extent.size() != 2) r.fail(where + ".extent", "expected [t0, t1]");
    cyl.extent_min_m = r.number(extent[0], where + ".extent[0]");
    cyl.extent_max_m = r.number(extent[1], where + ".extent[1]");
    if (cyl.extent_max_m < cyl.extent_min_m) r.fail(where + ".extent", "t1 < t0");
    p.shape = cyl;
  } else if (kind == "plane") {
    r.onlyKeys(j,
               {"id", "type", "normal", "offset", "boundary", "fit_rms", "points", "status",
                "sigma", "source"},
               where);
    PlanePrimitive plane;
    plane.normal_F = r.unitVector(r.field(j, "normal", where), where + ".normal");
    plane.offset_m = r.number(r.field(j, "offset", where), where + ".offset");
    if (auto it = j.find("boundary"); it != j.end()) {
      if (!it->is_array()) r.fail(where + ".boundary", "expected an array of points");
      for (std::size_t i = 0; i < it->size(); ++i) {
        plane.boundary_F.push_back(
            r.vector3((*it)[i], where + ".boundary[" + std::to_string(i) + "]"));
      }
    }
    p.shape = plane;
  } else if (kind == "quadric") {
    r.onlyKeys(j, {"id", "type", "coefficients", "fit_rms", "points", "status", "sigma", "source"},
               where);
    QuadricPrimitive quadric;
    const json& c = r.field(j, "coefficients", where);
    if (!c.is_array() || c.size() != 10) r.fail(where + ".coefficients", "expected 10 numbers");
    for (int i = 0; i < 10; ++i) {
      quadric.coefficients[i] = r.number(c[i], where + ".coefficients");
    }
    p.shape = quadric;
  } else if (kind == "sphere") {
    r.onlyKeys(j,
               {"id", "type", "center", "radius", "fit_rms", "points", "status", "sigma", "source"},
               where);
    SpherePrimitive sphere;
    sphere.center_F = r.vector3(r.field(j, "center", where), where + ".center");
    sphere.radius_m = r.number(r.field(j, "radius", where), where + ".radius");
    if (sphere.radius_m <= 0) {
      r.fail(where + ".radius", "radius must be > 0, got " + brief(j["radius"]));
    }
    p.shape = sphere;
  } else if (kind == "box") {
    r.onlyKeys(j,
               {"id", "type", "center", "orientation", "size", "faces", "face_regions", "fit_rms",
                "points", "status", "sigma", "source"},
               where);
    BoxPrimitive box;
    const Eigen::Vector3d center = r.vector3(r.field(j, "center", where), where + ".center");
    box.X_FB.linear() = r.rotation(r.field(j, "orientation", where), where + ".orientation");
    box.X_FB.translation() = center;
    box.size_m = r.vector3(r.field(j, "size", where), where + ".size");
    for (int a = 0; a < 3; ++a) {
      if (box.size_m[a] <= 0) {
        r.fail(where + ".size[" + std::to_string(a) + "]",
               "box size must be > 0, got " + brief(j["size"][a]));
      }
    }
    if (auto it = j.find("faces"); it != j.end()) {
      if (!it->is_array()) r.fail(where + ".faces", "expected an array of primitive ids");
      for (std::size_t i = 0; i < it->size(); ++i) {
        if (!(*it)[i].is_string()) {
          r.fail(where + ".faces[" + std::to_string(i) + "]",
                 "expected a primitive id, got " + brief((*it)[i]));
        }
        box.face_ids.push_back((*it)[i].get<std::string>());
      }
    }
    if (auto it = j.find("face_regions"); it != j.end()) {
      if (!it->is_array()) r.fail(where + ".face_regions", "expected an array of region labels");
      for (std::size_t i = 0; i < it->size(); ++i) {
        const json& v = (*it)[i];
        const std::string at = where + ".face_regions[" + std::to_string(i) + "]";
        if (!v.is_number_integer()) r.fail(at, "expected a region label, got " + brief(v));
        const auto value = v.get<std::int64_t>();
        if (value < -1 || value > std::numeric_limits<int>::max()) {
          r.fail(at, "region label out of range: " + brief(v));
        }
        box.face_regions.push_back(static_cast<int>(value));
      }
    }
    p.shape = box;
  } else if (kind == "torus_segment") {
    r.onlyKeys(j,
               {"id", "type", "center", "orientation", "major_radius", "minor_radius", "sweep",
                "joins", "fit_rms", "points", "status", "sigma", "source"},
               where);
    TorusSegmentPrimitive torus;
    torus.X_FT.translation() = r.vector3(r.field(j, "center", where), where + ".center");
    torus.X_FT.linear() = r.rotation(r.field(j, "orientation", where), where + ".orientation");
    for (auto [key, value] :
         {std::pair{"major_radius", &torus.major_radius_m},
          std::pair{"minor_radius", &torus.minor_radius_m}, std::pair{"sweep", &torus.sweep_rad}}) {
      *value = r.number(r.field(j, key, where), where + "." + key);
      if (*value <= 0) {
        r.fail(where + "." + key, std::string(key) + " must be > 0, got " + brief(j[key]));
      }
    }
    if (torus.minor_radius_m >= torus.major_radius_m) {
      r.fail(where + ".minor_radius", "minor_radius must be < major_radius (" +
                                          brief(j["major_radius"]) + "), got " +
                                          brief(j["minor_radius"]));
    }
    if (torus.sweep_rad > 2.0 * M_PI + 1e-9) {
      r.fail(where + ".sweep", "sweep must be <= 2 pi, got " + brief(j["sweep"]));
    }
    if (auto it = j.find("joins"); it != j.end()) {
      if (!it->is_array()) r.fail(where + ".joins", "expected an array of cylinder ids");
      for (std::size_t i = 0; i < it->size(); ++i) {
        if (!(*it)[i].is_string()) {
          r.fail(where + ".joins[" + std::to_string(i) + "]",
                 "expected a primitive id, got " + brief((*it)[i]));
        }
        torus.joins.push_back((*it)[i].get<std::string>());
      }
    }
    p.shape = torus;
  } else if (kind == "cone") {
    r.onlyKeys(
        j,
        {"id", "type", "axis", "extent", "radii", "fit_rms", "points", "status", "sigma", "source"},
        where);
    ConePrimitive cone;
    const json& axis = r.field(j, "axis", where);
    cone.axis_point_F = r.vector3(r.field(axis, "point", where + ".axis"), where + ".axis.point");
    cone.axis_direction_F =
        r.unitVector(r.field(axis, "direction", where + ".axis"), where + ".axis.direction");
    const json& extent = r.field(j, "extent", where);
    if (!extent.is_array() || extent.size() != 2) {
      r.fail(where + ".extent", "expected [t0, t1], got " + brief(extent));
    }
    cone.extent_min_m = r.number(extent[0], where + ".extent[0]");
    cone.extent_max_m = r.number(extent[1], where + ".extent[1]");
    if (cone.extent_max_m < cone.extent_min_m) r.fail(where + ".extent", "t1 < t0");
    const json& radii = r.field(j, "radii", where);
    if (!radii.is_array() || radii.size() != 2) {
      r.fail(where + ".radii", "expected [radius at t0, radius at t1], got " + brief(radii));
    }
    cone.radius_min_end_m = r.number(radii[0], where + ".radii[0]");
    cone.radius_max_end_m = r.number(radii[1], where + ".radii[1]");
    for (int e = 0; e < 2; ++e) {
      if ((e == 0 ? cone.radius_min_end_m : cone.radius_max_end_m) < 0) {
        r.fail(where + ".radii[" + std::to_string(e) + "]",
               "radius must be >= 0, got " + brief(radii[e]));
      }
    }
    if (cone.radius_min_end_m + cone.radius_max_end_m <= 0) {
      r.fail(where + ".radii", "the end radii must not both be 0");
    }
    p.shape = cone;
  } else {
    r.fail(where + ".type", "unknown primitive type '" + kind + "'");
  }
  if (auto it = j.find("fit_rms"); it != j.end()) {
    p.fit_rms_m = r.number(*it, where + ".fit_rms");
    if (p.fit_rms_m < 0) r.fail(where + ".fit_rms", "must be >= 0");
  }
  if (auto it = j.find("points"); it != j.end()) {
    if (!it->is_number_unsigned()) r.fail(where + ".points", "expected a count >= 0");
    p.point_count = it->get<std::size_t>();
  }
  if (auto it = j.find("status"); it != j.end()) {
    const std::string s = it->is_string() ? it->get<std::string>() : brief(*it);
    if (s == "candidate") {
      wp.status = Status::kCandidate;
    } else if (s == "accepted") {
      wp.status = Status::kAccepted;
    } else if (s == "rejected") {
      wp.status = Status::kRejected;
    } else {
      r.fail(where + ".status", "unknown status '" + s + "' (candidate|accepted|rejected)");
    }
  }
  if (auto it = j.find("sigma"); it != j.end() && it->is_object()) {
    p.sigma_radius_m = r.optionalNumber(*it, "radius", where + ".sigma");
    p.sigma_axis_rad = r.optionalNumber(*it, "axis_deg", where + ".sigma") * M_PI / 180.0;
    p.sigma_position_m = r.optionalNumber(*it, "position", where + ".sigma");
  }
  if (auto it = j.find("source"); it != j.end() && it->is_object()) {
    if (auto scans = it->find("scans"); scans != it->end() && scans->is_array()) {
      for (const auto& s : *scans) {
        if (!s.is_string()) r.fail(where + ".source.scans", "expected file names");
        wp.source_scans.push_back(s.get<std::string>());
      }
    }
    if (auto region = it->find("region"); region != it->end() && region->is_number_integer()) {
      const auto value = region->get<std::int64_t>();
      if (value < -1 || value > std::numeric_limits<int>::max()) {
        r.fail(where + ".source.region", "region label out of range: " + brief(*region));
      }
      p.region = static_cast<int>(value);
    }
  }
  return wp;
}

}  // namespace

std::string toString(Status status) {
  switch (status) {
    case Status::kCandidate:
      return "candidate";
    case Status::kAccepted:
      return "accepted";
    case Status::kRejected:
      return "rejected";
  }
  return "candidate";
}

std::string worldToJsonString(const WorldModel& world) {
  json j;
  j["format"] = kFormat;
  j["version"] = WorldModel::kFormatVersion;
  j["units"] = "m";
  json primitives = json::array();
  for (const auto& p : world.primitives) primitives.push_back(toJson(p));
  j["primitives"] = primitives;
  if (!world.joints.empty()) {
    json joints = json::array();
    for (const modeling::PipeJoint& joint : world.joints) {
      joints.push_back({{"a", joint.a},
                        {"b", joint.b},
                        {"kind", modeling::toString(joint.kind)},
                        {"point", {joint.p_F.x(), joint.p_F.y(), joint.p_F.z()}}});
    }
    j["joints"] = joints;
  }
  if (!world.valves.empty()) {
    json valves = json::array();
    for (const modeling::ValveComposite& v : world.valves) {
      valves.push_back({{"body", v.body},
                        {"pipes", v.pipes},
                        {"parts", v.parts},
                        {"point", {v.p_F.x(), v.p_F.y(), v.p_F.z()}}});
    }
    j["valves"] = valves;
  }
  return j.dump(1);
}

WorldModel worldFromJsonString(const std::string& text, const std::string& file) {
  const Reader r(file);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    ARTISAN_THROW(file, ": not valid JSON (byte ", e.byte, ")");
  } catch (const json::exception& e) {
    // e.g. out_of_range 406: a number like 1e999 that does not fit a double.
    ARTISAN_THROW(file, ": not valid JSON: ", e.what());
  }
  if (!j.is_object()) r.fail("top level", "expected a JSON object");
  const json& format = r.field(j, "format", "top level");
  if (format != kFormat) r.fail("format", "expected \"artisan-world\", got " + brief(format));
  const json& version = r.field(j, "version", "top level");
  if (!version.is_number_integer()) r.fail("version", "expected an integer");
  // Compared as 64-bit values: get<int>() would wrap 4294967297 to 1 and accept it.
  const bool newer =
      version.is_number_unsigned()
          ? version.get<std::uint64_t>() > static_cast<std::uint64_t>(WorldModel::kFormatVersion)
          : version.get<std::int64_t>() > WorldModel::kFormatVersion;
  if (newer) {
    r.fail("version", "version " + brief(version) + " is newer than this artisan reads (" +
                          std::to_string(WorldModel::kFormatVersion) + ")");
  }
  if (version.get<std::int64_t>() < 1) r.fail("version", "unknown version " + brief(version));
  if (auto it = j.find("units"); it != j.end() && *it != "m") {
    r.fail("units", "expected \"m\", got " + brief(*it));
  }
  r.onlyKeys(j, {"format", "version", "units", "primitives", "joints", "valves"}, "top level");
  const json& primitives = r.field(j, "primitives", "top level");
  if (!primitives.is_array()) r.fail("primitives", "expected an array");
  WorldModel world;
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    world.primitives.push_back(fromJson(r, primitives[i], "primitives[" + std::to_string(i) + "]"));
  }
  if (auto it = j.find("joints"); it != j.end()) {
    if (!it->is_array()) r.fail("joints", "expected an array");
    const auto isCylinder = [&](const std::string& id) {
      return std::any_of(world.primitives.begin(), world.primitives.end(), [&](const auto& p) {
        return p.primitive.id == id &&
               std::holds_alternative<modeling::CylinderPrimitive>(p.primitive.shape);
      });
    };
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string where = "joints[" + std::to_string(i) + "]";
      const json& e = (*it)[i];
      if (!e.is_object()) r.fail(where, "expected an object");
      r.onlyKeys(e, {"a", "b", "kind", "point"}, where);
      modeling::PipeJoint joint;
      for (auto [key, id] : {std::pair{"a", &joint.a}, std::pair{"b", &joint.b}}) {
        const json& v = r.field(e, key, where);
        if (!v.is_string()) r.fail(where + "." + key, "expected a primitive id");
        *id = v.get<std::string>();
        if (!isCylinder(*id))
          r.fail(where + "." + key, brief(v) + " is not a cylinder of this world");
      }
      if (joint.a == joint.b) r.fail(where, "a cylinder joined to itself");
      const json& kind = r.field(e, "kind", where);
      if (kind == "inline") {
        joint.kind = modeling::PipeJointKind::kInline;
      } else if (kind == "elbow") {
        joint.kind = modeling::PipeJointKind::kElbow;
      } else if (kind == "tee") {
        joint.kind = modeling::PipeJointKind::kTee;
      } else {
        r.fail(where + ".kind", "expected inline, elbow or tee, got " + brief(kind));
      }
      joint.p_F = r.vector3(r.field(e, "point", where), where + ".point");
      world.joints.push_back(std::move(joint));
    }
  }
  if (auto it = j.find("valves"); it != j.end()) {
    if (!it->is_array()) r.fail("valves", "expected an array");
    const auto kindOf = [&](const std::string& id) -> const modeling::PrimitiveShape* {
      for (const auto& p : world.primitives) {
        if (p.primitive.id == id) return &p.primitive.shape;
      }
      return nullptr;
    };
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string where = "valves[" + std::to_string(i) + "]";
      const json& e = (*it)[i];
      if (!e.is_object()) r.fail(where, "expected an object");
      r.onlyKeys(e, {"body", "pipes", "parts", "point"}, where);
      modeling::ValveComposite v;
      const json& body = r.field(e, "body", where);
      if (!body.is_string()) r.fail(where + ".body", "expected a primitive id");
      v.body = body.get<std::string>();
      const auto* shape = kindOf(v.body);
      if (shape == nullptr || !(std::holds_alternative<modeling::SpherePrimitive>(*shape) ||
                                std::holds_alternative<modeling::BoxPrimitive>(*shape))) {
        r.fail(where + ".body", brief(body) + " is not a sphere or box of this world");
      }
      for (auto [key, ids] : {std::pair{"pipes", &v.pipes}, std::pair{"parts", &v.parts}}) {
        const json& list = r.field(e, key, where);
        if (!list.is_array()) r.fail(where + "." + key, "expected an array of primitive ids");
        for (const json& id : list) {
          if (!id.is_string()) r.fail(where + "." + key, "expected primitive ids");
          const auto* s = kindOf(id.get<std::string>());
          const bool ok =
              s != nullptr &&
              (std::string(key) == "pipes" ? std::holds_alternative<modeling::CylinderPrimitive>(*s)
                                           : !std::holds_alternative<modeling::PlanePrimitive>(*s));
          if (!ok)
            r.fail(where + "." + key, brief(id) + " is not a " +
                                          (std::string(key) == "pipes" ? "cylinder" : "part") +
                                          " of this world");
          ids->push_back(id.get<std::string>());
        }
      }
      if (v.pipes.empty()) r.fail(where + ".pipes", "a valve needs at least one pipe");
      v.p_F = r.vector3(r.field(e, "point", where), where + ".point");
      world.valves.push_back(std::move(v));
    }
  }
  return world;
}

WorldModel loadWorld(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  ARTISAN_THROW_UNLESS(in.good(), path.string(), ": cannot open world file");
  std::ostringstream text;
  text << in.rdbuf();
  return worldFromJsonString(text.str(), path.string());
}

void connectPipes(WorldModel& world, const modeling::PipeConnectivityParams& params) {
  std::vector<modeling::Primitive> primitives;
  primitives.reserve(world.primitives.size());
  for (const WorldPrimitive& p : world.primitives) primitives.push_back(p.primitive);
  world.joints = modeling::findPipeJoints(primitives, params);
  world.valves = modeling::findValves(primitives);
}

void saveWorld(const WorldModel& world, const std::filesystem::path& path) {
  const std::string text = worldToJsonString(world);
  writeFileAtomically(path, [&](std::ostream& out) { out << text << '\n'; });
}

}  // namespace artisan::twin
