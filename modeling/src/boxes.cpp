#include "artisan/modeling/boxes.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>

#include "artisan/common/convex_hull.h"
#include "artisan/common/error.h"
#include "artisan/modeling/moments.h"
#include "trimmed_plane.h"

namespace artisan::modeling {
namespace {

struct Face {
  std::size_t index = 0;  ///< into the primitives
  const PlanePrimitive* plane = nullptr;
  std::size_t points = 0;
};

/// Planes fitted to quadric regions, by primitive index (the faces point into it).
using ExtraPlanes = std::vector<std::pair<std::size_t, PlanePrimitive>>;

/// Largest distance between two outline vertices.
double outlineSize(const std::vector<Eigen::Vector3d>& boundary) {
  double best = 0.0;
  for (std::size_t i = 0; i < boundary.size(); ++i) {
    for (std::size_t j = i + 1; j < boundary.size(); ++j) {
      best = std::max(best, (boundary[i] - boundary[j]).norm());
    }
  }
  return best;
}

/// Max and min signed distance of `outline` to plane n.x = d.
std::pair<double, double> signedRange(const std::vector<Eigen::Vector3d>& outline,
                                      const PlanePrimitive& plane) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Eigen::Vector3d& p : outline) {
    const double s = plane.normal_F.dot(p) - plane.offset_m;
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  return {lo, hi};
}

bool adjacent(const Face& a, const Face& b, const BoxParams& params, double gap_m) {
  const PlanePrimitive& pa = *a.plane;
  const PlanePrimitive& pb = *b.plane;
  if (std::abs(pa.normal_F.dot(pb.normal_F)) > std::sin(params.max_perpendicular_error_rad)) {
    return false;
  }
  // Convex edge: each face lies behind the other's plane (normals point to the sensor, out of
  // the box) and reaches it.
  const auto [b_lo, b_hi] = signedRange(pb.boundary_F, pa);
  const auto [a_lo, a_hi] = signedRange(pa.boundary_F, pb);
  if (std::abs(b_hi) > gap_m || std::abs(a_hi) > gap_m) return false;
  if (!(b_lo < -gap_m && a_lo < -gap_m)) return false;
  // The two edges overlap along the common edge direction.
  const Eigen::Vector3d e = pa.normal_F.cross(pb.normal_F).normalized();
  const auto extent = [&](const std::vector<Eigen::Vector3d>& outline) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const Eigen::Vector3d& p : outline) {
      lo = std::min(lo, e.dot(p));
      hi = std::max(hi, e.dot(p));
    }
    return std::pair{lo, hi};
  };
  const auto [a0, a1] = extent(pa.boundary_F);
  const auto [b0, b1] = extent(pb.boundary_F);
  const double overlap = std::min(a1, b1) - std::max(a0, b0);
  const double shorter = std::min(a1 - a0, b1 - b0);
  return shorter > 0 && overlap >= params.min_edge_overlap * shorter;
}

/// The box spanning the faces' outlines (see the file comment of boxes.h).
std::optional<BoxPrimitive> spanBox(const std::vector<const Face*>& faces,
                                    const std::vector<Primitive>& primitives) {
  Eigen::Matrix3d m;
  m.col(0) = faces[0]->plane->normal_F;
  m.col(1) = faces[1]->plane->normal_F;
  m.col(2) =
      faces.size() == 3 ? faces[2]->plane->normal_F : m.col(0).cross(m.col(1)).normalized().eval();
  if (m.determinant() < 0) m.col(2) *= -1.0;
  // The rotation nearest to the (nearly orthogonal) normals.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) return std::nullopt;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Face* f : faces) {
    for (const Eigen::Vector3d& p : f->plane->boundary_F) {
      const Eigen::Vector3d q = r.transpose() * p;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  }
  // Along a face's own normal, the face plane itself (not its tilted outline) bounds the box.
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const PlanePrimitive& plane = *faces[k]->plane;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : plane.boundary_F) mean += p;
    mean /= static_cast<double>(plane.boundary_F.size());
    const double s = r.col(static_cast<Eigen::Index>(k)).dot(mean);
    if (r.col(static_cast<Eigen::Index>(k)).dot(plane.normal_F) > 0) {
      hi(static_cast<Eigen::Index>(k)) = s;
    } else {
      lo(static_cast<Eigen::Index>(k)) = s;
    }
  }
  const Eigen::Vector3d size = hi - lo;
  if (!size.allFinite() || size.minCoeff() <= 0.0) return std::nullopt;
  BoxPrimitive box;
  box.X_FB.linear() = r;
  box.X_FB.translation() = r * (0.5 * (lo + hi));
  box.size_m = size;
  for (const Face* f : faces) {
    box.face_ids.push_back(primitives[f->index].id);
    box.face_regions.push_back(primitives[f->index].region);
  }
  return box;
}

}  // namespace

namespace {

void checkParams(const BoxParams& params, double sigma_m) {
  ARTISAN_THROW_UNLESS(
      params.max_perpendicular_error_rad > 0 && params.max_perpendicular_error_rad <= 0.5,
      "boxes: max_perpendicular_error_rad must be in (0, 0.5], got ",
      params.max_perpendicular_error_rad);
  ARTISAN_THROW_UNLESS(params.max_face_size_m > 0 && std::isfinite(params.max_face_size_m),
                       "boxes: max_face_size_m must be > 0, got ", params.max_face_size_m);
  ARTISAN_THROW_UNLESS(params.max_edge_gap_m >= 0 && params.edge_gap_sigmas >= 0 &&
                           std::isfinite(params.max_edge_gap_m) &&
                           std::isfinite(params.edge_gap_sigmas),
                       "boxes: max_edge_gap_m and edge_gap_sigmas must be >= 0");
  ARTISAN_THROW_UNLESS(params.min_edge_overlap > 0 && params.min_edge_overlap <= 1,
                       "boxes: min_edge_overlap must be in (0, 1], got ", params.min_edge_overlap);
  ARTISAN_THROW_UNLESS(params.min_inlier_fraction > 0 && params.min_inlier_fraction <= 1 &&
                           params.max_face_rms_sigma > 0,
                       "boxes: min_inlier_fraction must be in (0, 1] and max_face_rms_sigma > 0");
  ARTISAN_THROW_UNLESS(sigma_m > 0 && std::isfinite(sigma_m), "boxes: sigma_m must be > 0, got ",
                       sigma_m);
}

BoxReport findBoxesCore(std::vector<Primitive>& primitives, const BoxParams& params, double sigma_m,
                        const ExtraPlanes& extra) {
  BoxReport report;
  if (!params.enabled) return report;
  const double gap_m = params.max_edge_gap_m + params.edge_gap_sigmas * sigma_m;
  std::vector<Face> faces;
  const auto consider = [&](std::size_t i, const PlanePrimitive* plane) {
    if (plane == nullptr || plane->boundary_F.size() < 3) return;
    if (primitives[i].point_count < params.min_face_points) return;
    if (outlineSize(plane->boundary_F) > params.max_face_size_m) return;
    faces.push_back({i, plane, primitives[i].point_count});
  };
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    consider(i, std::get_if<PlanePrimitive>(&primitives[i].shape));
  }
  for (const auto& [i, plane] : extra) consider(i, &plane);
  const std::size_t n = faces.size();
  std::vector<std::vector<bool>> adj(n, std::vector<bool>(n, false));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      adj[i][j] = adj[j][i] = adjacent(faces[i], faces[j], params, gap_m);
    }
  }
  // Groups: corners of three faces first, then pairs; larger groups (more points) first.
  struct Group {
    std::vector<std::size_t> members;
    std::size_t points;
  };
  std::vector<Group> triples, pairs;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!adj[i][j]) continue;
      pairs.push_back({{i, j}, faces[i].points + faces[j].points});
      for (std::size_t k = j + 1; k < n; ++k) {
        if (adj[i][k] && adj[j][k]) {
          triples.push_back({{i, j, k}, faces[i].points + faces[j].points + faces[k].points});
        }
      }
    }
  }
  const auto byPoints = [](const Group& a, const Group& b) { return a.points > b.points; };
  std::stable_sort(triples.begin(), triples.end(), byPoints);
  std::stable_sort(pairs.begin(), pairs.end(), byPoints);
  std::vector<bool> used(n, false);
  std::vector<Primitive> boxes;
  for (const std::vector<Group>* groups : {&triples, &pairs}) {
    for (const Group& g : *groups) {
      if (std::any_of(g.members.begin(), g.members.end(), [&](std::size_t m) { return used[m]; }))
        continue;
      std::vector<const Face*> members;
      for (std::size_t m : g.members) members.push_back(&faces[m]);
      const auto box = spanBox(members, primitives);
      if (!box) continue;
      Primitive prim;
      prim.id = "box-" + std::to_string(boxes.size() + 1);
      double ss = 0.0;
      for (const Face* f : members) {
        const Primitive& face = primitives[f->index];
        ss += static_cast<double>(face.point_count) * face.fit_rms_m * face.fit_rms_m;
        prim.point_count += face.point_count;
      }
      prim.fit_rms_m = std::sqrt(ss / static_cast<double>(std::max<std::size_t>(1, g.points)));
      prim.region = primitives[members.front()->index].region;
      prim.shape = *box;
      boxes.push_back(std::move(prim));
      for (std::size_t m : g.members) used[m] = true;
      report.faces_replaced += g.members.size();
    }
  }
  std::set<std::size_t> drop;
  for (std::size_t i = 0; i < n; ++i) {
    if (used[i]) drop.insert(faces[i].index);
  }
  std::vector<Primitive> kept;
  kept.reserve(primitives.size() - drop.size() + boxes.size());
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    if (drop.count(i) == 0) kept.push_back(std::move(primitives[i]));
  }
  report.boxes = boxes.size();
  for (Primitive& b : boxes) kept.push_back(std::move(b));
  primitives = std::move(kept);
  return report;
}

}  // namespace

BoxReport findBoxes(std::vector<Primitive>& primitives, const BoxParams& params, double sigma_m) {
  checkParams(params, sigma_m);
  return findBoxesCore(primitives, params, sigma_m, {});
}

BoxReport findBoxes(std::vector<Primitive>& primitives, const GridMesh& mesh,
                    const std::vector<int>& quadric_labels, const BoxParams& params) {
  checkParams(params, mesh.sigma_m);
  ARTISAN_THROW_UNLESS(quadric_labels.size() == mesh.size(), "boxes: ", quadric_labels.size(),
                       " labels for a mesh of ", mesh.size(), " vertices");
  if (!params.enabled) return {};
  // Quadric regions that may be faces: their points, and each region's noise (the median
  // pixel sigma, as extraction uses).
  std::vector<int> wanted;  // region -> index into `regions`, -1
  std::vector<std::size_t> owner;
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    const int r = primitives[i].region;
    if (r < 0 || !std::holds_alternative<QuadricPrimitive>(primitives[i].shape)) continue;
    if (primitives[i].point_count < params.min_face_points) continue;
    if (static_cast<std::size_t>(r) >= wanted.size()) wanted.resize(r + 1, -1);
    wanted[r] = static_cast<int>(owner.size());
    owner.push_back(i);
  }
  std::vector<std::vector<Eigen::Vector3d>> pts(owner.size());
  std::vector<std::vector<double>> scale(owner.size());
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    const int r = quadric_labels[i];
    if (r < 0 || static_cast<std::size_t>(r) >= wanted.size() || wanted[r] < 0) continue;
    if (!mesh.p_FP[i].allFinite()) continue;
    pts[wanted[r]].push_back(mesh.p_FP[i]);
    scale[wanted[r]].push_back(mesh.sigmaAt(i) / mesh.sigma_m);
  }
  ExtraPlanes extra;
  for (std::size_t k = 0; k < owner.size(); ++k) {
    if (scale[k].empty()) continue;
    std::nth_element(scale[k].begin(), scale[k].begin() + scale[k].size() / 2, scale[k].end());
    const double vertex_sigma_m = scale[k][scale[k].size() / 2] * mesh.vertex_sigma_m;
    if (auto face = detail::trimmedPlane(pts[k], mesh.p_FS, vertex_sigma_m, params.min_face_points,
                                         params.min_inlier_fraction, params.max_face_rms_sigma)) {
      extra.emplace_back(owner[k], std::move(face->plane));
    }
  }
  return findBoxesCore(primitives, params, mesh.sigma_m, extra);
}

}  // namespace artisan::modeling
