#include "artisan/twin/evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "artisan/common/error.h"

namespace artisan::twin {
namespace {

/// Spheres and boxes: greedy one-to-one matching of centres (evaluation.h).
void evaluateSpheresAndBoxes(const WorldModel& world, const scenes::Scene& truth,
                             const std::vector<int>& visible_pixels, const EvaluationParams& params,
                             EvaluationReport& report) {
  ARTISAN_THROW_UNLESS(
      params.max_center_offset_m > 0 && params.max_center_offset_size_fraction >= 0,
      "max_center_offset_m must be > 0 and max_center_offset_size_fraction >= 0");
  for (const bool boxes : {false, true}) {
    std::vector<ShapeMatch>& matches = boxes ? report.boxes : report.spheres;
    struct Pair {
      std::size_t slot;
      int primitive;
      double offset_m;
    };
    std::vector<Pair> pairs;
    std::vector<double> tolerance;
    for (std::size_t oi = 0; oi < truth.objects.size(); ++oi) {
      const scenes::Object& object = truth.objects[oi];
      const auto* sphere = std::get_if<scenes::Sphere>(&object.shape);
      const auto* box = std::get_if<scenes::Box>(&object.shape);
      if (boxes ? box == nullptr : sphere == nullptr) continue;
      ShapeMatch m;
      m.truth_object = static_cast<int>(oi);
      m.truth_name = object.name;
      m.role = object.role;
      m.true_size_m = boxes ? Eigen::Vector3d(2.0 * box->half_size_m)
                            : Eigen::Vector3d::Constant(sphere->radius_m);
      if (!visible_pixels.empty()) {
        m.visible_pixels = visible_pixels[oi];
        m.visible = m.visible_pixels >= params.min_visible_pixels;
      }
      const double scale = boxes ? 0.5 * m.true_size_m.minCoeff() : sphere->radius_m;
      const double tol =
          std::max(params.max_center_offset_m, params.max_center_offset_size_fraction * scale);
      const std::size_t slot = matches.size();
      matches.push_back(m);
      const Eigen::Vector3d c_W = object.X_WO.translation();
      for (std::size_t pi = 0; pi < world.primitives.size(); ++pi) {
        const WorldPrimitive& wp = world.primitives[pi];
        if (wp.status == Status::kRejected) continue;
        Eigen::Vector3d centre;
        if (const auto* s = std::get_if<modeling::SpherePrimitive>(&wp.primitive.shape);
            s != nullptr && !boxes) {
          centre = s->center_F;
        } else if (const auto* b = std::get_if<modeling::BoxPrimitive>(&wp.primitive.shape);
                   b != nullptr && boxes) {
          centre = b->X_FB.translation();
        } else {
          continue;
        }
        const double offset = (centre - c_W).norm();
        if (offset <= tol) pairs.push_back({slot, static_cast<int>(pi), offset});
      }
    }
    std::sort(pairs.begin(), pairs.end(),
              [](const Pair& a, const Pair& b) { return a.offset_m < b.offset_m; });
    std::vector<bool> used(world.primitives.size(), false);
    for (const Pair& p : pairs) {
      ShapeMatch& m = matches[p.slot];
      if (m.primitive >= 0 || used[p.primitive]) continue;
      used[p.primitive] = true;
      const modeling::Primitive& prim = world.primitives[p.primitive].primitive;
      m.primitive = p.primitive;
      m.primitive_id = prim.id;
      m.center_offset_m = p.offset_m;
      if (boxes) {
        const auto& b = std::get<modeling::BoxPrimitive>(prim.shape);
        const Eigen::Matrix3d R_true = truth.objects[m.truth_object].X_WO.linear();
        for (int k = 0; k < 3; ++k) {
          Eigen::Index j = 0;
          (b.X_FB.linear().transpose() * R_true.col(k)).cwiseAbs().maxCoeff(&j);
          m.size_error_m[k] = b.size_m[j] - m.true_size_m[k];
        }
      } else {
        const auto& s = std::get<modeling::SpherePrimitive>(prim.shape);
        m.size_error_m.setConstant(s.radius_m - m.true_size_m.x());
      }
      m.max_abs_size_error_m = m.size_error_m.cwiseAbs().maxCoeff();
    }
    std::vector<int>& false_ids = boxes ? report.false_boxes : report.false_spheres;
    for (std::size_t pi = 0; pi < world.primitives.size(); ++pi) {
      const WorldPrimitive& wp = world.primitives[pi];
      if (wp.status == Status::kRejected || used[pi]) continue;
      const bool kind = boxes
                            ? std::holds_alternative<modeling::BoxPrimitive>(wp.primitive.shape)
                            : std::holds_alternative<modeling::SpherePrimitive>(wp.primitive.shape);
      if (kind) false_ids.push_back(static_cast<int>(pi));
    }
    for (const ShapeMatch& m : matches) {
      if (!m.visible) continue;
      ++(boxes ? report.true_boxes_visible : report.true_spheres_visible);
      if (m.primitive >= 0) ++(boxes ? report.true_boxes_found : report.true_spheres_found);
    }
  }
}

/// The middle point of a torus segment's centre line.
Eigen::Vector3d arcMiddle(const Eigen::Isometry3d& X_FT, double major_radius_m, double sweep_rad) {
  return X_FT * Eigen::Vector3d(major_radius_m * std::cos(0.5 * sweep_rad),
                                major_radius_m * std::sin(0.5 * sweep_rad), 0.0);
}

void evaluateTori(const WorldModel& world, const scenes::Scene& truth,
                  const std::vector<int>& visible_pixels, const EvaluationParams& params,
                  EvaluationReport& report) {
  struct Pair {
    std::size_t slot;
    int primitive;
    double offset_m;
  };
  std::vector<Pair> pairs;
  for (std::size_t oi = 0; oi < truth.objects.size(); ++oi) {
    const scenes::Object& object = truth.objects[oi];
    const auto* torus = std::get_if<scenes::TorusSegment>(&object.shape);
    if (torus == nullptr) continue;
    TorusMatch m;
    m.truth_object = static_cast<int>(oi);
    m.truth_name = object.name;
    m.role = object.role;
    m.true_major_radius_m = torus->major_radius_m;
    m.true_minor_radius_m = torus->minor_radius_m;
    m.true_sweep_rad = torus->sweep_rad;
    if (!visible_pixels.empty()) {
      m.visible_pixels = visible_pixels[oi];
      m.visible = m.visible_pixels >= params.min_visible_pixels;
    }
    const double tol = std::max(params.max_center_offset_m,
                                params.max_center_offset_size_fraction * torus->major_radius_m);
    const std::size_t slot = report.tori.size();
    report.tori.push_back(m);
    const Eigen::Vector3d mid_W = arcMiddle(object.X_WO, torus->major_radius_m, torus->sweep_rad);
    for (std::size_t pi = 0; pi < world.primitives.size(); ++pi) {
      const WorldPrimitive& wp = world.primitives[pi];
      if (wp.status == Status::kRejected) continue;
      const auto* t = std::get_if<modeling::TorusSegmentPrimitive>(&wp.primitive.shape);
      if (t == nullptr) continue;
      const double offset = (arcMiddle(t->X_FT, t->major_radius_m, t->sweep_rad) - mid_W).norm();
      if (offset <= tol) pairs.push_back({slot, static_cast<int>(pi), offset});
    }
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& a, const Pair& b) { return a.offset_m < b.offset_m; });
  std::vector<bool> used(world.primitives.size(), false);
  for (const Pair& p : pairs) {
    TorusMatch& m = report.tori[p.slot];
    if (m.primitive >= 0 || used[p.primitive]) continue;
    used[p.primitive] = true;
    const modeling::Primitive& prim = world.primitives[p.primitive].primitive;
    const auto& t = std::get<modeling::TorusSegmentPrimitive>(prim.shape);
    m.primitive = p.primitive;
    m.primitive_id = prim.id;
    m.midpoint_offset_m = p.offset_m;
    m.center_offset_m =
        (t.X_FT.translation() - truth.objects[m.truth_object].X_WO.translation()).norm();
    m.minor_radius_error_m = t.minor_radius_m - m.true_minor_radius_m;
    m.major_radius_error_m = t.major_radius_m - m.true_major_radius_m;
    m.sweep_error_rad = t.sweep_rad - m.true_sweep_rad;
  }
  for (std::size_t pi = 0; pi < world.primitives.size(); ++pi) {
    const WorldPrimitive& wp = world.primitives[pi];
    if (wp.status == Status::kRejected || used[pi]) continue;
    if (std::holds_alternative<modeling::TorusSegmentPrimitive>(wp.primitive.shape)) {
      report.false_tori.push_back(static_cast<int>(pi));
    }
  }
  for (const TorusMatch& m : report.tori) {
    if (!m.visible) continue;
    ++report.true_tori_visible;
    if (m.primitive >= 0) ++report.true_tori_found;
  }
}

/// Cones: the cylinders' greedy rule on the axis and the mid-extent point (evaluation.h).
void evaluateCones(const WorldModel& world, const scenes::Scene& truth,
                   const std::vector<int>& visible_pixels, const EvaluationParams& params,
                   EvaluationReport& report) {
  struct Pair {
    std::size_t slot;
    int primitive;
    double offset_m, angle_rad;
  };
  std::vector<Pair> pairs;
  for (std::size_t oi = 0; oi < truth.objects.size(); ++oi) {
    const scenes::Object& object = truth.objects[oi];
    const auto* cone = std::get_if<scenes::Cone>(&object.shape);
    if (cone == nullptr) continue;
    ConeMatch m;
    m.truth_object = static_cast<int>(oi);
    m.truth_name = object.name;
    m.role = object.role;
    m.true_radius_bottom_m = cone->radius_bottom_m;
    m.true_radius_top_m = cone->radius_top_m;
    m.true_length_m = cone->length_m;
    if (!visible_pixels.empty()) {
      m.visible_pixels = visible_pixels[oi];
      m.visible = m.visible_pixels >= params.min_visible_pixels;
    }
    const std::size_t slot = report.cones.size();
    report.cones.push_back(m);
    const Eigen::Vector3d c_W = object.X_WO.translation();
    const Eigen::Vector3d d_W = object.X_WO.linear().col(2);
    const double tolerance_m =
        std::max(params.max_axis_offset_m, params.max_axis_offset_radius_fraction *
                                               std::max(cone->radius_bottom_m, cone->radius_top_m));
    for (std::size_t pi = 0; pi < world.primitives.size(); ++pi) {
      if (world.primitives[pi].status == Status::kRejected) continue;
      const auto* rec = std::get_if<modeling::ConePrimitive>(&world.primitives[pi].primitive.shape);
      if (rec == nullptr) continue;
      const Eigen::Vector3d dir = rec->axis_direction_F.normalized();
      const double angle = std::acos(std::clamp(std::abs(dir.dot(d_W)), 0.0, 1.0));
      if (angle > params.max_axis_angle_rad) continue;
      const Eigen::Vector3d mid =
          rec->axis_point_F + dir * (0.5 * (rec->extent_min_m + rec->extent_max_m));
      const double along = (mid - c_W).dot(d_W);
      if (std::abs(along) > 0.5 * cone->length_m + tolerance_m) continue;
      const double offset = ((mid - c_W) - along * d_W).norm();
      if (offset > tolerance_m) continue;
      pairs.push_back({slot, static_cast<int>(pi), offset, angle});
    }
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& a, const Pair& b) { return a.offset_m < b.offset_m; });
  std::vector<bool> used(world.primitives.size(), false);
  for (const Pair& p : pairs) {
    ConeMatch& m = report.cones[p.slot];
    if (m.primitive >= 0 || used[p.primitive]) continue;
    used[p.primitive] = true;
    const auto& rec =
        std::get<modeling::ConePrimitive>(world.primitives[p.primitive].primitive.shape);
    const scenes::Object& object = truth.objects[m.truth_object];
    const Eigen::Vector3d c_W = object.X_WO.translation();
    const Eigen::Vector3d d_W = object.X_WO.linear().col(2);
    const Eigen::Vector3d dir = rec.axis_direction_F.normalized();
    const auto radiusAtTrueEnd = [&](double z_O) {
      return rec.radiusAt((c_W + z_O * d_W - rec.axis_point_F).dot(dir));
    };
    m.primitive = p.primitive;
    m.primitive_id = world.primitives[p.primitive].primitive.id;
    m.radius_bottom_error_m = radiusAtTrueEnd(-0.5 * m.true_length_m) - m.true_radius_bottom_m;
    m.radius_top_error_m = radiusAtTrueEnd(0.5 * m.true_length_m) - m.true_radius_top_m;
    m.axis_angle_error_rad = p.angle_rad;
    m.axis_offset_m = p.offset_m;
  }
  for (std::size_t pi = 0; pi < world.primitives.size(); ++pi) {
    if (world.primitives[pi].status == Status::kRejected || used[pi]) continue;
    if (std::holds_alternative<modeling::ConePrimitive>(world.primitives[pi].primitive.shape)) {
      report.false_cones.push_back(static_cast<int>(pi));
    }
  }
  for (const ConeMatch& m : report.cones) {
    if (!m.visible) continue;
    ++report.true_cones_visible;
    if (m.primitive >= 0) ++report.true_cones_found;
  }
}

}  // namespace

EvaluationReport evaluateCylinders(const WorldModel& world, const scenes::Scene& truth,
                                   const std::vector<int>& visible_pixels_per_object,
                                   const EvaluationParams& params) {
  ARTISAN_THROW_UNLESS(params.max_axis_angle_rad > 0 && params.max_axis_angle_rad <= M_PI / 2,
                       "max_axis_angle_rad must be in (0, pi/2], got ", params.max_axis_angle_rad);
  ARTISAN_THROW_UNLESS(params.max_axis_offset_m > 0, "max_axis_offset_m must be > 0, got ",
                       params.max_axis_offset_m);
  ARTISAN_THROW_UNLESS(
      visible_pixels_per_object.empty() || visible_pixels_per_object.size() == truth.objects.size(),
      "visible pixel counts: expected one per scene object (", truth.objects.size(), "), got ",
      visible_pixels_per_object.size());
  EvaluationReport report;
  // Candidate pairs (truth, primitive, offset), then greedy one-to-one by smallest offset.
  struct Pair {
    std::size_t truth_slot;
    int primitive;
    double offset_m, angle_rad;
  };
  std::vector<Pair> pairs;
  for (std::size_t oi = 0; oi < truth.objects.size(); ++oi) {
    const scenes::Object& object = truth.objects[oi];
    const auto* cyl = std::get_if<scenes::Cylinder>(&object.shape);
    if (cyl == nullptr) continue;
    CylinderMatch match;
    match.truth_object = static_cast<int>(oi);
    match.truth_name = object.name;
    match.role = object.role;
    match.true_radius_m = cyl->radius_m;
    if (!visible_pixels_per_object.empty()) {
      match.visible_pixels = visible_pixels_per_object[oi];
      match.visible = match.visible_pixels >= params.min_visible_pixels;
    }
    const std::size_t slot = report.cylinders.size();
    report.cylinders.push_back(match);
    const Eigen::Vector3d c_W = object.X_WO.translation();
    const Eigen::Vector3d d_W = object.X_WO.linear().col(2);
    const double tolerance_m =
        std::max(params.max_axis_offset_m, params.max_axis_offset_radius_fraction * cyl->radius_m);
    for (std::size_t pi = 0; pi < world.primitives.size(); ++pi) {
      if (world.primitives[pi].status == Status::kRejected) continue;
      const auto* rec =
          std::get_if<modeling::CylinderPrimitive>(&world.primitives[pi].primitive.shape);
      if (rec == nullptr) continue;
      const double cos_angle = std::abs(rec->axis_direction_F.normalized().dot(d_W));
      const double angle = std::acos(std::clamp(cos_angle, 0.0, 1.0));
      if (angle > params.max_axis_angle_rad) continue;
      const Eigen::Vector3d mid =
          rec->axis_point_F +
          rec->axis_direction_F.normalized() * (0.5 * (rec->extent_min_m + rec->extent_max_m));
      const double along = (mid - c_W).dot(d_W);
      if (std::abs(along) > 0.5 * cyl->length_m + tolerance_m) continue;
      const double offset = ((mid - c_W) - along * d_W).norm();
      if (offset > tolerance_m) continue;
      pairs.push_back({slot, static_cast<int>(pi), offset, angle});
    }
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& a, const Pair& b) { return a.offset_m < b.offset_m; });
  std::vector<bool> primitive_used(world.primitives.size(), false);
  for (const Pair& p : pairs) {
    CylinderMatch& m = report.cylinders[p.truth_slot];
    if (m.primitive >= 0 || primitive_used[p.primitive]) continue;
    primitive_used[p.primitive] = true;
    const auto& rec =
        std::get<modeling::CylinderPrimitive>(world.primitives[p.primitive].primitive.shape);
    m.primitive = p.primitive;
    m.primitive_id = world.primitives[p.primitive].primitive.id;
    m.radius_m = rec.radius_m;
    m.radius_quadric_m = rec.radius_quadric_m;
    m.radius_error_m = rec.radius_m - m.true_radius_m;
    m.axis_angle_error_rad = p.angle_rad;
    m.axis_offset_m = p.offset_m;
  }
  for (std::size_t pi = 0; pi < world.primitives.size(); ++pi) {
    if (world.primitives[pi].status == Status::kRejected) continue;
    if (std::holds_alternative<modeling::CylinderPrimitive>(world.primitives[pi].primitive.shape) &&
        !primitive_used[pi]) {
      report.false_cylinders.push_back(static_cast<int>(pi));
    }
  }
  for (auto& m : report.cylinders) {
    m.measurable = m.visible;  // without interior pixel counts (the overload below sets them)
    if (!m.visible) continue;
    ++report.true_cylinders_visible;
    if (m.primitive >= 0) ++report.true_cylinders_found;
  }
  report.true_cylinders_measurable = report.true_cylinders_visible;
  report.true_cylinders_measurable_found = report.true_cylinders_found;
  evaluateSpheresAndBoxes(world, truth, visible_pixels_per_object, params, report);
  evaluateTori(world, truth, visible_pixels_per_object, params, report);
  evaluateCones(world, truth, visible_pixels_per_object, params, report);
  return report;
}

LabelPixelCounts countLabelPixels(const std::vector<int>& labels, int width, int height,
                                  std::size_t n_objects) {
  ARTISAN_THROW_UNLESS(
      width > 0 && height > 0 && labels.size() == static_cast<std::size_t>(width) * height,
      "label pixel counts: ", labels.size(), " labels for a ", width, " x ", height, " image");
  LabelPixelCounts out;
  out.labelled.assign(n_objects, 0);
  out.interior.assign(n_objects, 0);
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const int label = labels[static_cast<std::size_t>(row) * width + col];
      if (label < 0) continue;
      ARTISAN_THROW_UNLESS(static_cast<std::size_t>(label) < n_objects,
                           "label pixel counts: label ", label, " at row ", row, ", column ", col,
                           " names no object (", n_objects, " objects)");
      ++out.labelled[static_cast<std::size_t>(label)];
      bool interior = row > 0 && row + 1 < height && col > 0 && col + 1 < width;
      for (int dr = -1; dr <= 1 && interior; ++dr) {
        for (int dc = -1; dc <= 1 && interior; ++dc) {
          interior = labels[static_cast<std::size_t>(row + dr) * width + (col + dc)] == label;
        }
      }
      if (interior) ++out.interior[static_cast<std::size_t>(label)];
    }
  }
  return out;
}

EvaluationReport evaluateCylinders(const WorldModel& world, const scenes::Scene& truth,
                                   const LabelPixelCounts& pixels, const EvaluationParams& params) {
  ARTISAN_THROW_UNLESS(params.min_interior_pixels >= 1, "min_interior_pixels must be >= 1, got ",
                       params.min_interior_pixels);
  ARTISAN_THROW_UNLESS(pixels.interior.size() == pixels.labelled.size(),
                       "label pixel counts: ", pixels.labelled.size(), " labelled but ",
                       pixels.interior.size(), " interior counts");
  EvaluationReport report = evaluateCylinders(world, truth, pixels.labelled, params);
  if (pixels.interior.empty()) return report;
  report.true_cylinders_measurable = 0;
  report.true_cylinders_measurable_found = 0;
  for (CylinderMatch& m : report.cylinders) {
    m.interior_pixels = pixels.interior[static_cast<std::size_t>(m.truth_object)];
    m.measurable = m.visible && m.interior_pixels >= params.min_interior_pixels;
    if (!m.measurable) continue;
    ++report.true_cylinders_measurable;
    if (m.primitive >= 0) ++report.true_cylinders_measurable_found;
  }
  return report;
}

}  // namespace artisan::twin

namespace artisan::twin {

HooverResult hooverMetrics(const std::vector<int>& truth_labels,
                           const std::vector<int>& machine_labels, const HooverParams& params) {
  ARTISAN_THROW_UNLESS(params.tolerance > 0.5 && params.tolerance <= 1.0,
                       "Hoover tolerance must be in (0.5, 1], got ", params.tolerance);
  ARTISAN_THROW_UNLESS(truth_labels.size() == machine_labels.size(),
                       "Hoover metrics: label images differ in size (", truth_labels.size(),
                       " truth pixels, ", machine_labels.size(), " machine pixels)");
  // Dense ids for both label sets.
  std::map<int, int> truth_id, machine_id;
  std::vector<long> truth_size_all;
  for (int label : truth_labels) {
    if (label < 0) continue;
    auto [it, inserted] = truth_id.try_emplace(label, static_cast<int>(truth_id.size()));
    if (inserted) truth_size_all.push_back(0);
    ++truth_size_all[it->second];
  }
  std::vector<bool> truth_kept(truth_size_all.size());
  for (std::size_t m = 0; m < truth_size_all.size(); ++m) {
    truth_kept[m] = truth_size_all[m] >= params.min_truth_region_pixels;
  }
  std::vector<long> truth_size(truth_size_all.size(), 0), machine_size;
  std::map<std::pair<int, int>, long> overlap;
  for (std::size_t i = 0; i < truth_labels.size(); ++i) {
    const int m = truth_labels[i] >= 0 ? truth_id[truth_labels[i]] : -1;
    if (m >= 0 && !truth_kept[m]) continue;  // tiny truth regions are out of the comparison
    int n = -1;
    if (machine_labels[i] >= 0) {
      auto [it, inserted] =
          machine_id.try_emplace(machine_labels[i], static_cast<int>(machine_id.size()));
      if (inserted) machine_size.push_back(0);
      n = it->second;
      ++machine_size[n];
    }
    if (m >= 0) ++truth_size[m];
    if (m >= 0 && n >= 0) ++overlap[{m, n}];
  }
  const double T = params.tolerance;
  const std::size_t M = truth_size.size(), N = machine_size.size();
  std::vector<bool> truth_done(M, false), machine_done(N, false);
  HooverResult result;
  for (std::size_t m = 0; m < M; ++m) result.truth_regions += truth_kept[m] ? 1 : 0;
  result.machine_regions = static_cast<int>(N);
  // Correct detections.
  for (const auto& [mn, o] : overlap) {
    const auto [m, n] = mn;
    if (o >= T * truth_size[m] && o >= T * machine_size[n] && !truth_done[m] && !machine_done[n]) {
      truth_done[m] = machine_done[n] = true;
      ++result.correct;
    }
  }
  // Over-segmentation: truth m covered by >= 2 machine regions each mostly inside m.
  for (std::size_t m = 0; m < M; ++m) {
    if (truth_done[m] || !truth_kept[m]) continue;
    long sum = 0;
    std::vector<int> parts;
    for (const auto& [mn, o] : overlap) {
      if (mn.first == static_cast<int>(m) && !machine_done[mn.second] &&
          o >= T * machine_size[mn.second]) {
        sum += o;
        parts.push_back(mn.second);
      }
    }
    if (parts.size() >= 2 && sum >= T * truth_size[m]) {
      truth_done[m] = true;
      for (int n : parts) machine_done[n] = true;
      ++result.over_segmented;
    }
  }
  // Under-segmentation: machine n covering >= 2 truth regions each mostly inside n.
  for (std::size_t n = 0; n < N; ++n) {
    if (machine_done[n]) continue;
    long sum = 0;
    std::vector<int> parts;
    for (const auto& [mn, o] : overlap) {
      if (mn.second == static_cast<int>(n) && !truth_done[mn.first] &&
          o >= T * truth_size[mn.first]) {
        sum += o;
        parts.push_back(mn.first);
      }
    }
    if (parts.size() >= 2 && sum >= T * machine_size[n]) {
      machine_done[n] = true;
      for (int m : parts) truth_done[m] = true;
      ++result.under_segmented;
    }
  }
  for (std::size_t m = 0; m < M; ++m) result.missed += (truth_kept[m] && !truth_done[m]) ? 1 : 0;
  for (std::size_t n = 0; n < N; ++n) result.noise += machine_done[n] ? 0 : 1;
  return result;
}

}  // namespace artisan::twin
