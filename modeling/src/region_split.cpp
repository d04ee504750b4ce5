#include "artisan/modeling/region_split.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <unordered_map>

#include "artisan/common/error.h"
#include "small_util.h"

namespace artisan::modeling {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Hypothesis {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< on the axis
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit
  double radius = 0.0;
};

/// The cylinder through two oriented points: its axis is perpendicular to both normals, its
/// centre where the two normal lines cross in the cross-section. Normals point out of the
/// surface (towards the sensor), so the centre lies behind both points.
std::optional<Hypothesis> fromPair(const Eigen::Vector3d& p1, const Eigen::Vector3d& n1,
                                   const Eigen::Vector3d& p2, const Eigen::Vector3d& n2,
                                   double min_sin) {
  Eigen::Vector3d a = n1.cross(n2);
  const double s = a.norm();
  if (!(s >= min_sin)) return std::nullopt;
  a /= s;
  const Eigen::Vector3d e1 = detail::anyPerpendicular(a);
  const Eigen::Vector3d e2 = a.cross(e1);
  const Eigen::Vector2d q1(p1.dot(e1), p1.dot(e2));
  const Eigen::Vector2d q2(p2.dot(e1), p2.dot(e2));
  const Eigen::Vector2d m1 = Eigen::Vector2d(n1.dot(e1), n1.dot(e2)).normalized();
  const Eigen::Vector2d m2 = Eigen::Vector2d(n2.dot(e1), n2.dot(e2)).normalized();
  // q1 + s1 m1 = q2 + s2 m2.
  Eigen::Matrix2d m;
  m << m1, -m2;
  const double det = m.determinant();
  if (std::abs(det) < 1e-9) return std::nullopt;
  const Eigen::Vector2d st = m.inverse() * (q2 - q1);
  if (!(st(0) < 0.0 && st(1) < 0.0)) return std::nullopt;  // the centre must lie behind both
  const Eigen::Vector2d c2 = q1 + st(0) * m1;
  Hypothesis h;
  h.axis = a;
  h.point = c2.x() * e1 + c2.y() * e2 + p1.dot(a) * a;
  h.radius = 0.5 * ((q1 - c2).norm() + (q2 - c2).norm());
  return h;
}

}  // namespace

std::vector<RegionSplit> splitMixedRegions(const GridMesh& mesh, QuadricSegmentation& quadrics,
                                           const std::vector<int>& candidates,
                                           const RegionSplitParams& params,
                                           const ExtractionParams& extraction) {
  ARTISAN_THROW_UNLESS(params.min_region_points >= 18 && params.hypotheses >= 1 &&
                           params.pair_window_px >= 1 && params.refinements >= 0 &&
                           params.max_rounds >= 1,
                       "region split: need min_region_points >= 18, hypotheses >= 1, "
                       "pair_window_px >= 1, refinements >= 0, max_rounds >= 1, got ",
                       params.min_region_points, ", ", params.hypotheses, ", ",
                       params.pair_window_px, ", ", params.refinements, ", ", params.max_rounds);
  ARTISAN_THROW_UNLESS(params.min_pair_angle_rad > 0 &&
                           params.min_pair_angle_rad < std::numbers::pi / 2 &&
                           params.inlier_sigma > 0 && params.max_normal_angle_rad > 0 &&
                           params.max_normal_angle_rad <= std::numbers::pi / 2 &&
                           params.min_remainder_fraction > 0 && params.min_remainder_fraction < 1,
                       "region split: need 0 < min_pair_angle_rad < pi/2, inlier_sigma > 0, 0 < "
                       "max_normal_angle_rad <= pi/2, 0 < min_remainder_fraction < 1, got ",
                       params.min_pair_angle_rad, ", ", params.inlier_sigma, ", ",
                       params.max_normal_angle_rad, ", ", params.min_remainder_fraction);
  ARTISAN_THROW_UNLESS(quadrics.labels.size() == mesh.size(),
                       "region split: ", quadrics.labels.size(), " labels for a mesh of ",
                       mesh.size(), " vertices");
  std::vector<RegionSplit> splits;
  if (!params.enabled || candidates.empty()) return splits;

  // Pixels of each candidate region, and a pixel -> position-in-region map for the pair search.
  std::vector<int> slot(quadrics.regions.size(), -1);
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const int label = candidates[c];
    ARTISAN_THROW_UNLESS(label >= 0 && static_cast<std::size_t>(label) < quadrics.regions.size(),
                         "region split: candidate region ", label, " of ", quadrics.regions.size());
    slot[label] = static_cast<int>(c);
  }
  std::vector<std::vector<std::size_t>> pixels(candidates.size());
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    const int label = quadrics.labels[i];
    if (label >= 0 && slot[label] >= 0 && mesh.vertex(i)) pixels[slot[label]].push_back(i);
  }
  std::vector<int> local(mesh.size(), -1);
  // reconstruct's mesh carries no per-vertex normals (MeshParams::vertex_normals): the
  // candidates' own are computed here, the same vectors.
  const bool mesh_normals = mesh.normal_F.size() == mesh.size();
  std::vector<Eigen::Vector3d> normal_of(mesh_normals ? 0 : mesh.size(),
                                         Eigen::Vector3d::Constant(kNaN));
  if (!mesh_normals) {
    for (const auto& px : pixels)
      for (std::size_t i : px) normal_of[i] = meshVertexNormal(mesh, i);
  }
  const auto normalAt = [&](std::size_t i) -> const Eigen::Vector3d& {
    return mesh_normals ? mesh.normal_F[i] : normal_of[i];
  };
  const double cos_normal = std::cos(params.max_normal_angle_rad);
  const double min_sin = std::sin(params.min_pair_angle_rad);
  const auto vertexSigma = [&](std::size_t i) {
    const double s = mesh.vertex_sigma_m * mesh.sigmaAt(i) / mesh.sigma_m;
    return std::sqrt(s * s + mesh.waviness_rms_m2);
  };

  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const std::vector<std::size_t>& px = pixels[c];
    const std::size_t n = px.size();
    if (n < params.min_region_points) continue;
    const int label = candidates[c];
    for (std::size_t k = 0; k < n; ++k) local[px[k]] = static_cast<int>(k);
    std::vector<double> sigma(n);
    for (std::size_t k = 0; k < n; ++k) sigma[k] = vertexSigma(px[k]);

    const auto isInlier = [&](const Hypothesis& h, std::size_t k) {
      const Eigen::Vector3d d = mesh.p_FP[px[k]] - h.point;
      const Eigen::Vector3d perp = d - d.dot(h.axis) * h.axis;
      const double rho = perp.norm();
      if (!(std::abs(rho - h.radius) <= params.inlier_sigma * sigma[k])) return false;
      const Eigen::Vector3d& nv = normalAt(px[k]);
      return !nv.allFinite() || !(rho > 0) || nv.dot(perp) >= cos_normal * rho;
    };
    // Hypotheses are scored on an even subsample of large regions.
    const std::size_t stride = std::max<std::size_t>(1, n / 1500);
    const auto score = [&](const Hypothesis& h) {
      std::size_t count = 0;
      for (std::size_t k = 0; k < n; k += stride) count += isInlier(h, k);
      return count;
    };

    std::mt19937 rng(params.seed + static_cast<std::uint32_t>(label) * 2654435761U);
    std::uniform_int_distribution<std::size_t> pick(0, n - 1);
    std::uniform_int_distribution<int> offset(-params.pair_window_px, params.pair_window_px);
    std::optional<Hypothesis> best;
    std::size_t best_score = 0;
    for (int t = 0; t < params.hypotheses; ++t) {
      const std::size_t i = px[pick(rng)];
      const int row = static_cast<int>(i) / mesh.width + offset(rng);
      const int col = static_cast<int>(i) % mesh.width + offset(rng);
      if (row < 0 || row >= mesh.height || col < 0 || col >= mesh.width) continue;
      const std::size_t j = mesh.index(row, col);
      if (j == i || local[j] < 0) continue;
      const Eigen::Vector3d& n1 = normalAt(i);
      const Eigen::Vector3d& n2 = normalAt(j);
      if (!n1.allFinite() || !n2.allFinite()) continue;
      const auto h = fromPair(mesh.p_FP[i], n1, mesh.p_FP[j], n2, min_sin);
      if (!h || h->radius < extraction.min_radius_m || h->radius > extraction.max_radius_m)
        continue;
      const std::size_t s = score(*h);
      if (s > best_score) {
        best_score = s;
        best = h;
      }
    }
    std::vector<char> in(n, 0);
    if (best) {
      for (int round = 0;; ++round) {
        std::vector<Eigen::Vector3d> pts;
        std::vector<Eigen::Vector3d> nrm;
        std::vector<double> inlier_sigma;
        for (std::size_t k = 0; k < n; ++k) {
          in[k] = isInlier(*best, k);
          if (!in[k]) continue;
          pts.push_back(mesh.p_FP[px[k]]);
          nrm.push_back(normalAt(px[k]));
          inlier_sigma.push_back(sigma[k]);
        }
        if (round == params.refinements || pts.size() < extraction.min_cylinder_points) break;
        std::nth_element(inlier_sigma.begin(), inlier_sigma.begin() + inlier_sigma.size() / 2,
                         inlier_sigma.end());
        const CylinderFitResult fit =
            fitCylinder(pts, mesh.p_FS, inlier_sigma[inlier_sigma.size() / 2], extraction, &nrm);
        const CylinderPrimitive& cyl = fit.cylinder;
        if (!(cyl.radius_m >= extraction.min_radius_m && cyl.radius_m <= extraction.max_radius_m) ||
            !cyl.axis_point_F.allFinite() || !cyl.axis_direction_F.allFinite())
          break;
        best->point = cyl.axis_point_F;
        best->axis = cyl.axis_direction_F.normalized();
        best->radius = cyl.radius_m;
      }
    }
    // The largest mesh-connected set of inliers.
    std::vector<int> component(n, -1);
    std::vector<std::size_t> stack;
    int best_component = -1;
    std::size_t best_size = 0;
    int n_components = 0;
    for (std::size_t seed = 0; seed < n && best; ++seed) {
      if (!in[seed] || component[seed] >= 0) continue;
      const int id = n_components++;
      std::size_t size = 0;
      component[seed] = id;
      stack.assign(1, seed);
      while (!stack.empty()) {
        const std::size_t k = stack.back();
        stack.pop_back();
        ++size;
        const std::size_t i = px[k];
        const int row = static_cast<int>(i) / mesh.width;
        const int col = static_cast<int>(i) % mesh.width;
        for (int e = 0; e < 8; ++e) {
          if (!mesh.linked(i, e)) continue;
          const std::size_t j = mesh.index(row + kMeshDr[e], col + kMeshDc[e]);
          const int lj = local[j];
          if (lj < 0 || !in[lj] || component[lj] >= 0) continue;
          component[lj] = id;
          stack.push_back(static_cast<std::size_t>(lj));
        }
      }
      if (size > best_size) {
        best_size = size;
        best_component = id;
      }
    }
    const std::size_t remainder = n - best_size;
    if (best_component >= 0 && best_size >= extraction.min_cylinder_points &&
        static_cast<double>(remainder) >= params.min_remainder_fraction * static_cast<double>(n)) {
      const int new_label = static_cast<int>(quadrics.regions.size());
      QuadricRegion region;
      region.count = best_size;
      quadrics.regions.push_back(region);
      quadrics.regions[label].count -= std::min(quadrics.regions[label].count, best_size);
      for (std::size_t k = 0; k < n; ++k) {
        if (component[k] == best_component) quadrics.labels[px[k]] = new_label;
      }
      splits.push_back({label, new_label, best_size, remainder, best->radius});
    }
    for (std::size_t k = 0; k < n; ++k) local[px[k]] = -1;
  }
  return splits;
}

std::optional<MergeBackoff> undoWorstQuadricMerge(const GridMesh& mesh,
                                                  const PlanarSegmentation& planar,
                                                  QuadricSegmentation& quadrics, int region,
                                                  std::size_t min_part_points,
                                                  const QuadricSegmentationParams& params) {
  ARTISAN_THROW_UNLESS(region >= 0 && static_cast<std::size_t>(region) < quadrics.regions.size(),
                       "merge back-off: region ", region, " out of range (",
                       quadrics.regions.size(), " regions)");
  ARTISAN_THROW_UNLESS(
      quadrics.labels.size() == mesh.size() && planar.labels.size() == mesh.size() &&
          quadrics.region_of_planar.size() == planar.regions.size(),
      "merge back-off: labels do not match the mesh (", quadrics.labels.size(), " quadric, ",
      planar.labels.size(), " planar labels, ", mesh.size(), " vertices)");
  QuadricRegion& whole = quadrics.regions[static_cast<std::size_t>(region)];
  if (whole.planar_regions.size() < 2) return std::nullopt;
  // Union-find over the region's patches, replaying its merges in order; the side that each
  // merge joined on (its drop root's set at that time) could be cut off again by undoing it.
  std::unordered_map<int, int> parent;
  std::unordered_map<int, std::size_t> size;
  for (const int k : whole.planar_regions) {
    parent[k] = k;
    size[k] = planar.regions[static_cast<std::size_t>(k)].count;
  }
  const auto root = [&](int k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  std::vector<const QuadricMerge*> merges;
  for (const QuadricMerge& m : quadrics.history) {
    if (parent.count(m.keep) != 0 && parent.count(m.drop) != 0) merges.push_back(&m);
  }
  std::size_t total = 0;
  for (const int k : whole.planar_regions) total += size[k];
  // Each patch's quadric moments in a frame of the region's own (centroid, RMS spread), as
  // segmentQuadrics accumulates them, for the error of any union of patches.
  std::unordered_map<int, std::size_t> slot;
  for (std::size_t j = 0; j < whole.planar_regions.size(); ++j) slot[whole.planar_regions[j]] = j;
  const MomentFrame frame = centredFrame([&](const auto& f) {
    for (std::size_t i = 0; i < mesh.size(); ++i) {
      const int l = planar.labels[i];
      if (l >= 0 && slot.count(l) != 0) f(mesh.p_FP[i]);
    }
  });
  std::vector<QuadricMoments> moments(whole.planar_regions.size());
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    const int l = planar.labels[i];
    if (l < 0) continue;
    const auto it = slot.find(l);
    if (it != slot.end()) moments[it->second].add(frame.toLocal(mesh.p_FP[i]), mesh.weight(i));
  }
  // The error of a union of patches as segmentQuadrics scores it: one patch's is its plane's.
  const auto errorOf = [&](const std::vector<int>& patches) {
    if (patches.size() == 1 && params.normalization == QuadricNormalization::kTaubin)
      return planar.regions[static_cast<std::size_t>(patches.front())].plane.sum_sq_m2;
    QuadricMoments sum;
    for (const int k : patches) sum += moments[slot[k]];
    return sum.fitError(frame, params.normalization);
  };
  const double whole_error = errorOf(whole.planar_regions);
  // The merge whose undoing lowers the fit error most, of those leaving two parts that can
  // each hold a cylinder: where two objects' patches were joined, their union fits worst
  // against the two parts. (The queue's own cost of a merge is no guide here: it is relative
  // to the parts' errors at the time, and a big region's merges can come out cheap.)
  bool chosen = false;
  double best_drop = 0.0;
  std::vector<char> best_side;  // per patch slot: on the chosen merge's drop side
  std::unordered_map<int, std::vector<int>> members;
  for (const int k : whole.planar_regions) members[k] = {k};
  for (const QuadricMerge* m : merges) {
    const int keep = root(m->keep);
    const int drop = root(m->drop);
    const std::size_t side = size[drop];
    if (side >= min_part_points && total - side >= min_part_points) {
      std::vector<int> rest;
      std::vector<char> in_side(whole.planar_regions.size(), 0);
      for (const int k : members[drop]) in_side[slot[k]] = 1;
      for (const int k : whole.planar_regions) {
        if (in_side[slot[k]] == 0) rest.push_back(k);
      }
      const double reduction = whole_error - errorOf(members[drop]) - errorOf(rest);
      if (!chosen || reduction > best_drop) {
        chosen = true;
        best_drop = reduction;
        best_side = std::move(in_side);
      }
    }
    parent[drop] = keep;
    size[keep] += side;
    auto& into = members[keep];
    const auto& from = members[drop];
    into.insert(into.end(), from.begin(), from.end());
    members.erase(drop);
  }
  if (!chosen) return std::nullopt;
  std::vector<int> kept, moved;
  for (const int k : whole.planar_regions) (best_side[slot[k]] != 0 ? moved : kept).push_back(k);

  const int new_label = static_cast<int>(quadrics.regions.size());
  QuadricRegion part;
  part.planar_regions = moved;
  for (const int k : moved) {
    part.count += planar.regions[static_cast<std::size_t>(k)].count;
    quadrics.region_of_planar[static_cast<std::size_t>(k)] = new_label;
  }
  part.flat = isFlatPatchSet(mesh, planar, moved, params);
  QuadricRegion rest;
  rest.planar_regions = kept;
  for (const int k : kept) rest.count += planar.regions[static_cast<std::size_t>(k)].count;
  rest.flat = isFlatPatchSet(mesh, planar, kept, params);
  quadrics.regions[static_cast<std::size_t>(region)] = std::move(rest);
  quadrics.regions.push_back(std::move(part));
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    const int l = planar.labels[i];
    if (l >= 0 && quadrics.region_of_planar[static_cast<std::size_t>(l)] == new_label)
      quadrics.labels[i] = new_label;
  }
  const QuadricRegion& kept_region = quadrics.regions[static_cast<std::size_t>(region)];
  return MergeBackoff{region, new_label, kept_region.count, quadrics.regions.back().count,
                      best_drop};
}

}  // namespace artisan::modeling
