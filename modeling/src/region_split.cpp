#include "artisan/modeling/region_split.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <unordered_map>
#include <utility>
#include <variant>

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

bool isCurved(const Primitive& p) {
  return !std::holds_alternative<PlanePrimitive>(p.shape) &&
         !std::holds_alternative<QuadricPrimitive>(p.shape);
}

std::vector<char> curvedRegions(const Extraction& extraction, std::size_t n_regions) {
  std::vector<char> out(n_regions, 0);
  for (const Primitive& p : extraction.primitives) {
    if (p.region >= 0 && static_cast<std::size_t>(p.region) < n_regions && isCurved(p))
      out[static_cast<std::size_t>(p.region)] = 1;
  }
  return out;
}

void joinQuadricRegions(QuadricSegmentation& seg, int into, int from) {
  QuadricRegion& a = seg.regions[static_cast<std::size_t>(into)];
  QuadricRegion& b = seg.regions[static_cast<std::size_t>(from)];
  for (const int k : b.planar_regions) seg.region_of_planar[static_cast<std::size_t>(k)] = into;
  a.planar_regions.insert(a.planar_regions.end(), b.planar_regions.begin(), b.planar_regions.end());
  a.count += b.count;
  a.flat = false;
  b = QuadricRegion{};
  for (int& l : seg.labels) {
    if (l == from) l = into;
  }
}

Extraction extractAmong(const GridMesh& mesh, const QuadricSegmentation& seg,
                        const std::vector<char>& focus, const ExtractionParams& params,
                        const RangeImage& averaged, double sigma_m, bool flat_context_only) {
  std::vector<char> context = focus;
  context.resize(seg.regions.size(), 0);
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    const int l = seg.labels[i];
    if (l < 0 || focus.size() <= static_cast<std::size_t>(l) ||
        focus[static_cast<std::size_t>(l)] == 0)
      continue;
    const int row = static_cast<int>(i) / mesh.width;
    const int col = static_cast<int>(i) % mesh.width;
    for (int k = 0; k < 8; ++k) {
      if (!mesh.linked(i, k)) continue;
      const int n = seg.labels[mesh.index(row + kMeshDr[k], col + kMeshDc[k])];
      if (n >= 0 && (!flat_context_only || seg.regions[static_cast<std::size_t>(n)].flat))
        context[static_cast<std::size_t>(n)] = 1;
    }
  }
  QuadricSegmentation probe;
  probe.regions = seg.regions;
  probe.labels.resize(seg.labels.size());
  for (std::size_t i = 0; i < seg.labels.size(); ++i) {
    const int l = seg.labels[i];
    probe.labels[i] = l >= 0 && context[static_cast<std::size_t>(l)] != 0 ? l : -1;
  }
  return extractPrimitives(mesh, probe, params, &averaged, sigma_m);
}

namespace {

/// The noise variance the joins are judged by, m^2, over the pixels of regions `members`: the
/// frames' own spread where the image has it for most of them (the median of
/// RangeImage::temporal_var_m2 over its chi^2_d median, d = returns - 1, as extraction's
/// temporal noise reference), else the median of the pixels' range noise (sigma_px, else
/// sigma_m). The frames' spread is the one that holds the noise a least-squares plane of a
/// 2-D patch leaves (chi^2 = n - 3): the spatial estimate holds curvature and edges too.
double noiseVariance(const RangeImage& averaged, double sigma_m, const std::vector<int>& original,
                     const std::vector<int>& members) {
  std::vector<float> temporal, spatial;
  std::vector<std::uint8_t> returns;
  const bool has_temporal = averaged.temporal_var_m2.size() == original.size() &&
                            averaged.frame_count.size() == original.size();
  for (std::size_t i = 0; i < original.size(); ++i) {
    if (std::find(members.begin(), members.end(), original[i]) == members.end() ||
        !averaged.valid(i))
      continue;
    const bool own = !averaged.sigma_px.empty() && std::isfinite(averaged.sigma_px[i]) &&
                     averaged.sigma_px[i] > 0;
    const double sigma = own ? static_cast<double>(averaged.sigma_px[i]) : sigma_m;
    spatial.push_back(static_cast<float>(sigma * sigma));
    if (has_temporal && std::isfinite(averaged.temporal_var_m2[i]) &&
        averaged.frame_count[i] >= 3) {
      temporal.push_back(averaged.temporal_var_m2[i]);
      returns.push_back(averaged.frame_count[i]);
    }
  }
  const auto median = [](auto& v) {
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return static_cast<double>(*mid);
  };
  if (temporal.size() >= 10 && 2 * temporal.size() >= spatial.size()) {
    const double d = median(returns) - 1.0;
    return median(temporal) / std::pow(1.0 - 2.0 / (9.0 * d), 3.0);
  }
  return spatial.empty() ? sigma_m * sigma_m : median(spatial);
}

/// Chi^2 of the points of regions `members` (labels `original`) from a cylinder (orthogonal
/// distance to its surface) and from each region's own least-squares plane, at noise variance
/// `sigma2_m2`. A plane's chi^2 is taken as at least its n - 3 degrees of freedom: a strip one
/// pixel thick is a line, which a plane through it and the rays fits exactly, noise and all.
struct StripChi2 {
  double cylinder = 0.0;
  double planes = 0.0;
};

StripChi2 stripChi2(const RangeImage& averaged, double sigma2_m2, const std::vector<int>& original,
                    const std::vector<int>& members, const CylinderPrimitive& cylinder) {
  StripChi2 out;
  std::vector<PlaneMoments> planes(members.size());
  const Eigen::Vector3d& u = cylinder.axis_direction_F;
  for (std::size_t i = 0; i < original.size(); ++i) {
    const auto it = std::find(members.begin(), members.end(), original[i]);
    if (it == members.end() || !averaged.valid(i)) continue;
    const Eigen::Vector3d p = averaged.point_F(i);
    const Eigen::Vector3d d = p - cylinder.axis_point_F;
    const double e = (d - d.dot(u) * u).norm() - cylinder.radius_m;
    out.cylinder += e * e / sigma2_m2;
    planes[static_cast<std::size_t>(it - members.begin())].add(p);
  }
  for (const PlaneMoments& m : planes) out.planes += std::max(m.fitError() / sigma2_m2, m.w - 3.0);
  return out;
}

}  // namespace

std::vector<StripJoin> joinStripsIntoCylinders(
    const GridMesh& mesh, const PlanarSegmentation& planar, QuadricSegmentation& quadrics,
    const Extraction& extraction, const RangeImage& averaged, double sigma_m,
    const QuadricSegmentationParams& quadric_params, const ExtractionParams& extraction_params,
    const StripJoinParams& params) {
  ARTISAN_THROW_UNLESS(params.min_strip_points >= 3,
                       "strip joins: min_strip_points must be >= 3, got ", params.min_strip_points);
  ARTISAN_THROW_UNLESS(params.min_boundary_edges >= 1,
                       "strip joins: min_boundary_edges must be >= 1, got ",
                       params.min_boundary_edges);
  ARTISAN_THROW_UNLESS(params.max_probes >= 0, "strip joins: max_probes must be >= 0, got ",
                       params.max_probes);
  ARTISAN_THROW_UNLESS(sigma_m > 0.0 && std::isfinite(sigma_m),
                       "strip joins: sigma_m must be > 0, got ", sigma_m);
  ARTISAN_THROW_UNLESS(params.max_error_increase_sigma2 > 0.0,
                       "strip joins: max_error_increase_sigma2 must be > 0, got ",
                       params.max_error_increase_sigma2);
  ARTISAN_THROW_UNLESS(
      quadrics.labels.size() == mesh.size() && averaged.range_m.size() == mesh.size(),
      "strip joins: labels (", quadrics.labels.size(), ") or image (", averaged.range_m.size(),
      ") do not match the mesh (", mesh.size(), ")");
  std::vector<StripJoin> out;
  if (!params.enabled || params.max_probes == 0) return out;
  const std::size_t n_regions = quadrics.regions.size();
  const std::vector<char> curved = curvedRegions(extraction, n_regions);
  std::vector<char> part(n_regions, 0);
  for (std::size_t r = 0; r < n_regions; ++r)
    part[r] = curved[r] == 0 && quadrics.regions[r].count >= params.min_strip_points;
  const std::vector<int> original = quadrics.labels;

  // Shared boundaries between candidates, with the continuity votes of the edges whose two
  // one-sided normals are defined.
  struct Shared {
    std::size_t edges = 0;
    std::size_t defined = 0;
    std::size_t continuous = 0;
  };
  std::map<std::pair<int, int>, Shared> shared;
  const double cos_max = std::cos(quadric_params.max_boundary_normal_angle_rad);
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    const int li = original[i];
    if (li < 0 || part[static_cast<std::size_t>(li)] == 0) continue;
    const int row = static_cast<int>(i) / mesh.width;
    const int col = static_cast<int>(i) % mesh.width;
    for (int k = 0; k < 4; ++k) {
      if (!mesh.linked(i, k)) continue;
      const std::size_t j = mesh.index(row + kMeshDr[k], col + kMeshDc[k]);
      const int lj = original[j];
      if (lj < 0 || lj == li || part[static_cast<std::size_t>(lj)] == 0) continue;
      Shared& s = shared[{std::min(li, lj), std::max(li, lj)}];
      ++s.edges;
      const Eigen::Vector3d ni = oneSidedNormal(mesh, original, i, quadric_params.normal_window_px);
      const Eigen::Vector3d nj = oneSidedNormal(mesh, original, j, quadric_params.normal_window_px);
      if (!ni.allFinite() || !nj.allFinite()) continue;
      ++s.defined;
      if (std::abs(ni.dot(nj)) >= cos_max) ++s.continuous;
    }
  }
  const auto noCrease = [](const Shared& s) { return 2 * s.continuous >= s.defined; };
  // The case this stage is for: the quadric stage could not judge the boundary (at least half
  // of its edges have an undefined one-sided normal on one side). Where it could, its merge
  // had the pair's union to judge already.
  const auto unjudged = [](const Shared& s) { return 2 * s.defined <= s.edges; };

  int probes = 0;
  double sigma2 = 0.0;  // the pair's noise variance, kept while its union grows
  // Joins b into a on a copy, extracts the union; the cylinder it makes and its E_T against
  // the strips' planes (the survivor's members so far count as its cylinder's).
  struct Joined {
    QuadricSegmentation seg;
    double et = 0.0;
    double union_chi2 = 0.0;  ///< the union's cylinder over the members and b
  };
  const auto tryJoin = [&](int a, int b, const std::vector<int>& members, double chi2_a,
                           bool gated) -> std::optional<Joined> {
    ++probes;
    QuadricSegmentation probe = quadrics;
    joinQuadricRegions(probe, a, b);
    std::vector<char> focus(probe.regions.size(), 0);
    focus[static_cast<std::size_t>(a)] = 1;
    const Extraction e =
        extractAmong(mesh, probe, focus, extraction_params, averaged, sigma_m, true);
    for (const Primitive& p : e.primitives) {
      if (p.region != a) continue;
      const auto* cylinder = std::get_if<CylinderPrimitive>(&p.shape);
      if (cylinder == nullptr) return std::nullopt;
      std::vector<int> all = members;
      all.push_back(b);
      const double union_chi2 = stripChi2(averaged, sigma2, original, all, *cylinder).cylinder;
      const double plane_b = stripChi2(averaged, sigma2, original, {b}, *cylinder).planes;
      const double et = union_chi2 - chi2_a - plane_b;
      if (gated && !(et <= params.max_error_increase_sigma2)) return std::nullopt;
      return Joined{std::move(probe), et, union_chi2};
    }
    return std::nullopt;
  };

  std::vector<std::pair<double, std::pair<int, int>>> pairs;
  for (const auto& [key, s] : shared) {
    if (s.edges < params.min_boundary_edges || !noCrease(s)) continue;
    if (!unjudged(s)) continue;
    // A flat union has no curvature to find (two pieces of one plane).
    std::vector<int> patches = quadrics.regions[static_cast<std::size_t>(key.first)].planar_regions;
    const auto& more = quadrics.regions[static_cast<std::size_t>(key.second)].planar_regions;
    patches.insert(patches.end(), more.begin(), more.end());
    if (isFlatPatchSet(mesh, planar, patches, quadric_params)) continue;
    const std::size_t larger =
        std::max(quadrics.regions[static_cast<std::size_t>(key.first)].count,
                 quadrics.regions[static_cast<std::size_t>(key.second)].count);
    pairs.push_back({static_cast<double>(s.edges) / static_cast<double>(larger), key});
  }
  std::sort(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) {
    return x.first > y.first || (x.first == y.first && x.second < y.second);
  });
  for (const auto& [score, key] : pairs) {
    const auto [a, b] = key;
    if (part[static_cast<std::size_t>(a)] == 0 || part[static_cast<std::size_t>(b)] == 0) continue;
    if (probes >= params.max_probes) break;
    // The pair: chi^2 of a's own plane (a's plane is the rival, not a cylinder yet).
    std::vector<int> members{a};
    sigma2 = noiseVariance(averaged, sigma_m, original, {a, b});
    const double plane_a =
        stripChi2(averaged, sigma2, original, members, CylinderPrimitive{}).planes;
    auto joined = tryJoin(a, b, members, plane_a, true);
    if (!joined) continue;
    quadrics = std::move(joined->seg);
    part[static_cast<std::size_t>(a)] = 0;
    part[static_cast<std::size_t>(b)] = 0;
    members.push_back(b);
    double chi2_a = joined->union_chi2;
    StripJoin join;
    join.region = a;
    join.absorbed.push_back(b);
    join.error_increase_sigma2.push_back(joined->et);
    // Growth: the neighbouring strip with the largest share of its boundary on the union
    // first; a's cylinder (its chi^2 over the members) is now the rival of a + c.
    while (probes < params.max_probes) {
      std::vector<std::pair<double, int>> order;
      std::map<int, Shared> next;
      for (const auto& [k2, s] : shared) {
        const bool first_in = std::find(members.begin(), members.end(), k2.first) != members.end();
        const bool second_in =
            std::find(members.begin(), members.end(), k2.second) != members.end();
        if (first_in == second_in) continue;
        const int c = first_in ? k2.second : k2.first;
        if (part[static_cast<std::size_t>(c)] == 0) continue;
        Shared& t = next[c];
        t.edges += s.edges;
        t.defined += s.defined;
        t.continuous += s.continuous;
      }
      for (const auto& [c, s] : next) {
        if (s.edges < params.min_boundary_edges || !noCrease(s)) continue;
        order.push_back(
            {static_cast<double>(s.edges) /
                 static_cast<double>(quadrics.regions[static_cast<std::size_t>(c)].count),
             c});
      }
      std::sort(order.begin(), order.end(), [](const auto& x, const auto& y) {
        return x.first > y.first || (x.first == y.first && x.second < y.second);
      });
      bool grew = false;
      for (const auto& [share, c] : order) {
        if (probes >= params.max_probes) break;
        auto grown = tryJoin(a, c, members, chi2_a, false);
        if (!grown) continue;
        quadrics = std::move(grown->seg);
        chi2_a = grown->union_chi2;
        part[static_cast<std::size_t>(c)] = 0;
        members.push_back(c);
        join.absorbed.push_back(c);
        join.error_increase_sigma2.push_back(grown->et);
        grew = true;
        break;
      }
      if (!grew) break;
    }
    join.points = quadrics.regions[static_cast<std::size_t>(a)].count;
    out.push_back(std::move(join));
  }
  return out;
}

}  // namespace artisan::modeling
