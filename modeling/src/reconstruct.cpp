#include "artisan/modeling/reconstruct.h"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <unordered_map>
#include <variant>

#include "artisan/common/cancel.h"
#include "artisan/common/error.h"

namespace artisan::modeling {

namespace {

/// After a merge (new_index: old primitive index -> new), the support reports follow their
/// primitives; a merged cylinder's report holds the union of its pieces' supports.
void remapSupport(std::vector<SupportRefinement>& reports,
                  const std::vector<std::size_t>& new_index,
                  const std::vector<Primitive>& primitives) {
  std::vector<SupportRefinement> out;
  std::unordered_map<std::size_t, std::size_t> at;  // new primitive index -> position in out
  for (SupportRefinement& r : reports) {
    if (r.primitive >= new_index.size()) continue;
    const std::size_t target = new_index[r.primitive];
    r.primitive = target;
    const auto [it, added] = at.emplace(target, out.size());
    if (added) {
      out.push_back(std::move(r));
      continue;
    }
    SupportRefinement& m = out[it->second];
    m.pixels.insert(m.pixels.end(), r.pixels.begin(), r.pixels.end());
    std::sort(m.pixels.begin(), m.pixels.end());
    m.pixels.erase(std::unique(m.pixels.begin(), m.pixels.end()), m.pixels.end());
    m.support_points = m.pixels.size();
    m.region_points += r.region_points;
    m.refit = m.refit || r.refit;
  }
  for (SupportRefinement& m : out) {
    if (const auto* c = std::get_if<CylinderPrimitive>(&primitives[m.primitive].shape))
      m.radius_after_m = c->radius_m;
  }
  reports = std::move(out);
}

/// Wall-clock and this thread's CPU time per stage: on a loaded machine the wall time of a
/// stage says little about its cost; the CPU time is what the 50 ms target is about.
class Stopwatch {
 public:
  StageTiming lap(std::string stage) {
    const auto now = std::chrono::steady_clock::now();
    const double cpu = threadCpuSeconds();
    StageTiming t{std::move(stage), std::chrono::duration<double>(now - last_).count(),
                  cpu - last_cpu_};
    last_ = now;
    last_cpu_ = cpu;
    return t;
  }

 private:
  static double threadCpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  double last_cpu_ = threadCpuSeconds();
};

std::array<std::uint8_t, 3> labelColour(int label) {
  if (label < 0) return {0, 0, 0};
  // A hash spreading consecutive labels over the hue circle, never too dark.
  std::uint32_t h = static_cast<std::uint32_t>(label) * 2654435761U;
  return {static_cast<std::uint8_t>(64 + (h >> 24) % 192),
          static_cast<std::uint8_t>(64 + (h >> 16) % 192),
          static_cast<std::uint8_t>(64 + (h >> 8) % 192)};
}

/// The quadric regions whose cylinder `extraction` rejected and that a back-off or a split can
/// search: enough points, some curvature, no curved primitive.
std::vector<int> rejectedCylinderRegions(const Extraction& extraction, std::size_t n_regions,
                                         std::size_t min_points) {
  const std::vector<char> has_curved = curvedRegions(extraction, n_regions);
  std::vector<int> out;
  for (const RejectedCandidate& r : extraction.rejected) {
    if (r.kind != "cylinder" || r.region < 0 || static_cast<std::size_t>(r.region) >= n_regions ||
        has_curved[static_cast<std::size_t>(r.region)] || r.point_count < min_points)
      continue;
    // No curvature to look for.
    if (r.reason.rfind("a plane explains the points within the noise", 0) == 0) continue;
    if (std::find(out.begin(), out.end(), r.region) == out.end()) out.push_back(r.region);
  }
  return out;
}

/// MergeBackoffParams: undoes merges of rejected regions on a trial copy of `quadric`, depth
/// by depth, then tries the parts that are still not curved pairwise together; `quadric`
/// becomes the trial with every region none of whose parts (nor the parts they were joined
/// with) came out curved restored whole, regions renumbered. Returns the merges undone in the
/// regions kept split, with their final labels; `joins` counts the pairs joined.
std::vector<MergeBackoff> backOffRejectedMerges(
    const GridMesh& mesh, const PlanarSegmentation& planar, QuadricSegmentation& quadric,
    const Extraction& extraction, const ReconstructionParams& params, const RangeImage& averaged,
    double sigma_m, std::size_t& joins) {
  const MergeBackoffParams& bp = params.merge_backoff;
  joins = 0;
  ARTISAN_THROW_UNLESS(bp.min_part_points >= 1 && bp.max_depth >= 1 && bp.max_regroup_probes >= 0,
                       "merge back-off: need min_part_points >= 1, max_depth >= 1 and "
                       "max_regroup_probes >= 0, got ",
                       bp.min_part_points, ", ", bp.max_depth, ", ", bp.max_regroup_probes);
  QuadricSegmentation trial = quadric;
  std::vector<int> origin(trial.regions.size());
  std::iota(origin.begin(), origin.end(), 0);
  std::vector<MergeBackoff> steps;
  std::vector<int> candidates =
      rejectedCylinderRegions(extraction, trial.regions.size(), 2 * bp.min_part_points);
  std::vector<char> walked(trial.regions.size(), 0);
  // The regions of the trial that came from a walked region (its parts, and what was left).
  const auto walkedRegions = [&] {
    std::vector<char> out(trial.regions.size(), 0);
    for (std::size_t r = 0; r < trial.regions.size(); ++r)
      out[r] = walked[static_cast<std::size_t>(origin[r])];
    return out;
  };
  Extraction latest;
  for (int depth = 0; depth < bp.max_depth && !candidates.empty(); ++depth) {
    bool any = false;
    for (const int region : candidates) {
      if (const auto step = undoWorstQuadricMerge(mesh, planar, trial, region, bp.min_part_points,
                                                  params.quadric)) {
        const int root = origin[static_cast<std::size_t>(region)];
        origin.push_back(root);
        walked[static_cast<std::size_t>(root)] = 1;
        steps.push_back(*step);
        any = true;
      }
    }
    if (!any) break;
    latest = extractAmong(mesh, trial, walkedRegions(), params.extraction, averaged, sigma_m);
    candidates.clear();
    for (const int r :
         rejectedCylinderRegions(latest, trial.regions.size(), 2 * bp.min_part_points)) {
      if (walked[static_cast<std::size_t>(origin[static_cast<std::size_t>(r)])] != 0)
        candidates.push_back(r);
    }
  }
  if (steps.empty()) return {};
  const std::size_t n_original = quadric.regions.size();
  // Origins whose parts were joined again are one group (union-find over the origins).
  std::vector<int> group(n_original);
  std::iota(group.begin(), group.end(), 0);
  const auto groupOf = [&](int o) {
    while (group[static_cast<std::size_t>(o)] != o)
      o = group[static_cast<std::size_t>(o)] =
          group[static_cast<std::size_t>(group[static_cast<std::size_t>(o)])];
    return o;
  };
  bool any_regroup = false;
  if (bp.max_regroup_probes > 0) {
    // Parts that are still no curved primitive, joined pairwise through the mesh: a pipe that
    // the planar stage cut lengthwise into strips, each strip merged with a neighbour (a
    // tee's branch, a post) before the two strips met, comes back only when its strips are
    // tried together.
    const std::vector<char> curved_now = curvedRegions(latest, trial.regions.size());
    std::vector<char> part(trial.regions.size(), 0);
    for (std::size_t r = 0; r < trial.regions.size(); ++r) {
      part[r] = walked[static_cast<std::size_t>(origin[r])] != 0 && curved_now[r] == 0 &&
                trial.regions[r].count >= bp.min_part_points;
    }
    std::map<std::pair<int, int>, std::size_t> shared;
    for (std::size_t i = 0; i < mesh.size(); ++i) {
      const int li = trial.labels[i];
      if (li < 0 || part[static_cast<std::size_t>(li)] == 0) continue;
      const int row = static_cast<int>(i) / mesh.width;
      const int col = static_cast<int>(i) % mesh.width;
      for (int k = 0; k < 4; ++k) {
        if (!mesh.linked(i, k)) continue;
        const int lj = trial.labels[mesh.index(row + kMeshDr[k], col + kMeshDc[k])];
        if (lj < 0 || lj == li || part[static_cast<std::size_t>(lj)] == 0) continue;
        ++shared[{std::min(li, lj), std::max(li, lj)}];
      }
    }
    std::vector<std::pair<std::size_t, std::pair<int, int>>> pairs;
    for (const auto& [key, edges] : shared) {
      if (edges >= params.quadric.min_boundary_edges) pairs.push_back({edges, key});
    }
    std::sort(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) {
      return x.first > y.first || (x.first == y.first && x.second < y.second);
    });
    int probes = 0;
    for (const auto& [edges, key] : pairs) {
      const auto [a, b] = key;
      if (part[static_cast<std::size_t>(a)] == 0 || part[static_cast<std::size_t>(b)] == 0)
        continue;
      if (probes++ >= bp.max_regroup_probes) break;
      // The union, judged as extraction would judge it.
      QuadricSegmentation probe = trial;
      joinQuadricRegions(probe, a, b);
      std::vector<char> focus(probe.regions.size(), 0);
      focus[static_cast<std::size_t>(a)] = 1;
      const Extraction e = extractAmong(mesh, probe, focus, params.extraction, averaged, sigma_m);
      if (curvedRegions(e, probe.regions.size())[static_cast<std::size_t>(a)] == 0) continue;
      trial = std::move(probe);
      any_regroup = true;
      ++joins;
      part[static_cast<std::size_t>(a)] = 0;
      part[static_cast<std::size_t>(b)] = 0;
      group[static_cast<std::size_t>(groupOf(origin[static_cast<std::size_t>(b)]))] =
          groupOf(origin[static_cast<std::size_t>(a)]);
    }
  }
  if (any_regroup) {
    latest = extractAmong(mesh, trial, walkedRegions(), params.extraction, averaged, sigma_m);
  }
  std::vector<char> success(n_original, 0);
  {
    const std::vector<char> curved_final = curvedRegions(latest, trial.regions.size());
    for (std::size_t r = 0; r < trial.regions.size(); ++r) {
      if (curved_final[r] != 0) success[static_cast<std::size_t>(groupOf(origin[r]))] = 1;
    }
  }
  // Regions of unsuccessful origins go back whole, into their origin's label.
  for (std::size_t r = n_original; r < trial.regions.size(); ++r) {
    const int o = origin[r];
    if (success[static_cast<std::size_t>(groupOf(o))] != 0) continue;
    joinQuadricRegions(trial, o, static_cast<int>(r));
  }
  for (std::size_t o = 0; o < n_original; ++o) {  // the restored regions' own flatness
    if (success[static_cast<std::size_t>(groupOf(static_cast<int>(o)))] == 0)
      trial.regions[o].flat = quadric.regions[o].flat;
  }
  // Drop the regions left empty; labels are renumbered in order.
  std::vector<int> new_label(trial.regions.size(), -1);
  std::vector<QuadricRegion> kept;
  for (std::size_t r = 0; r < trial.regions.size(); ++r) {
    if (trial.regions[r].planar_regions.empty() && r >= n_original) continue;
    new_label[r] = static_cast<int>(kept.size());
    kept.push_back(std::move(trial.regions[r]));
  }
  trial.regions = std::move(kept);
  for (int& l : trial.labels) {
    if (l >= 0) l = new_label[static_cast<std::size_t>(l)];
  }
  for (int& l : trial.region_of_planar) {
    if (l >= 0) l = new_label[static_cast<std::size_t>(l)];
  }
  std::vector<MergeBackoff> applied;
  for (MergeBackoff s : steps) {
    if (success[static_cast<std::size_t>(groupOf(origin[static_cast<std::size_t>(s.region)]))] == 0)
      continue;
    s.region = new_label[static_cast<std::size_t>(s.region)];
    s.new_region = new_label[static_cast<std::size_t>(s.new_region)];
    applied.push_back(s);
  }
  quadric = std::move(trial);
  return applied;
}

}  // namespace

ModelResult reconstruct(const std::vector<OrganizedScan>& frames,
                        const ReconstructionParams& params) {
  ARTISAN_THROW_UNLESS(!frames.empty(), "reconstruct: no frames");
  ModelResult out;
  Stopwatch clock;
  out.roi = resolveRoi(params.roi, frames.front().width, frames.front().height);
  RangeImage averaged = averageFrames(frames, out.roi, params.averaging);
  out.timings.push_back(clock.lap("temporal averaging"));
  throwIfCancelled("modeling (after temporal averaging)");
  if (params.sigma_m > 0) {
    out.sigma_m = params.sigma_m;
  } else {
    const NoiseEstimate noise = estimateRangeNoise(averaged, params.noise);
    out.sigma_m = noise.sigma_m;
    out.noise_band_range_m = noise.band_range_m;
    out.noise_band_sigma_m = noise.band_sigma_m;
    if (params.range_dependent_noise) setPixelSigma(averaged, noise);
  }
  out.timings.push_back(clock.lap("noise estimate"));
  throwIfCancelled("modeling (after noise estimate)");
  out.smoothed = smoothRange(averaged, out.sigma_m, params.smoothing);
  out.sigma_smoothed_m = out.sigma_m * out.smoothed.noise_scale;
  out.timings.push_back(clock.lap("spatial smoothing"));
  throwIfCancelled("modeling (after spatial smoothing)");
  // Extraction computes the vertex normals it needs (curved regions only).
  MeshParams mesh_params = params.mesh;
  mesh_params.vertex_normals = false;
  out.mesh = buildMesh(out.smoothed, out.sigma_m, mesh_params);
  out.waviness = estimateWaviness(out.mesh, params.waviness);
  out.mesh.waviness_m2 = out.waviness.excess_m2;
  out.mesh.waviness_rms_m2 = out.waviness.rms_m2;
  if (!out.waviness.band_range_m.empty()) {
    out.mesh.waviness_px.assign(out.mesh.size(), 0.0F);
    for (std::size_t i = 0; i < out.mesh.size(); ++i) {
      if (!out.mesh.vertex(i)) continue;
      out.mesh.waviness_px[i] =
          static_cast<float>(out.waviness.excessAt((out.mesh.p_FP[i] - out.mesh.p_FS).norm()));
    }
  }
  for (std::size_t i = 0; i < out.mesh.size(); ++i) out.mesh_vertices += out.mesh.vertex(i);
  out.mesh_edges = out.mesh.edgeCount();
  out.timings.push_back(clock.lap("mesh"));
  throwIfCancelled("modeling (after mesh)");
  PlanarSegmentation planar = segmentPlanes(out.mesh, params.planar);
  out.planar_regions = planar.regions.size();
  out.timings.push_back(clock.lap("planar segmentation"));
  throwIfCancelled("modeling (after planar segmentation)");
  QuadricSegmentation quadric = segmentQuadrics(out.mesh, planar, params.quadric);
  out.quadric_regions = quadric.regions.size();
  out.timings.push_back(clock.lap("quadric segmentation"));
  throwIfCancelled("modeling (after quadric segmentation)");
  Extraction extraction =
      extractPrimitives(out.mesh, quadric, params.extraction, &averaged, out.sigma_m);
  out.timings.push_back(clock.lap("primitive extraction"));
  throwIfCancelled("modeling (after primitive extraction)");
  if (params.merge_backoff.enabled) {
    out.merge_backoffs = backOffRejectedMerges(out.mesh, planar, quadric, extraction, params,
                                               averaged, out.sigma_m, out.merge_backoff_joins);
    if (!out.merge_backoffs.empty()) {
      extraction = extractPrimitives(out.mesh, quadric, params.extraction, &averaged, out.sigma_m);
    }
    out.quadric_regions = quadric.regions.size();
    out.timings.push_back(clock.lap("merge back-off"));
    throwIfCancelled("modeling (after merge back-off)");
  }
  if (params.region_split.enabled) {
    // Regions tried without a split, and the split-off parts, are not searched again; a
    // remainder is (it can hold another pipe).
    std::vector<char> done(quadric.regions.size(), 0);
    for (int round = 0; round < params.region_split.max_rounds; ++round) {
      std::vector<int> candidates;
      for (const int region : rejectedCylinderRegions(extraction, quadric.regions.size(),
                                                      params.region_split.min_region_points)) {
        if (done[static_cast<std::size_t>(region)] != 0) continue;
        done[static_cast<std::size_t>(region)] = 1;
        candidates.push_back(region);
      }
      const auto splits =
          splitMixedRegions(out.mesh, quadric, candidates, params.region_split, params.extraction);
      if (splits.empty()) break;
      done.resize(quadric.regions.size(), 1);
      for (const RegionSplit& s : splits) done[s.region] = 0;
      out.region_splits.insert(out.region_splits.end(), splits.begin(), splits.end());
      extraction = extractPrimitives(out.mesh, quadric, params.extraction, &averaged, out.sigma_m);
      throwIfCancelled("modeling (after region split)");
    }
    out.quadric_regions = quadric.regions.size();
    out.timings.push_back(clock.lap("region split"));
  }
  if (params.strip_joins.enabled) {
    out.strip_joins =
        joinStripsIntoCylinders(out.mesh, planar, quadric, extraction, averaged, out.sigma_m,
                                params.quadric, params.extraction, params.strip_joins);
    if (!out.strip_joins.empty()) {
      extraction = extractPrimitives(out.mesh, quadric, params.extraction, &averaged, out.sigma_m);
    }
    out.timings.push_back(clock.lap("strip joins"));
    throwIfCancelled("modeling (after strip joins)");
  }
  out.primitives = std::move(extraction.primitives);
  findBoxes(out.primitives, out.mesh, quadric.labels, params.boxes);
  out.timings.push_back(clock.lap("boxes"));
  if (params.merge_coplanar_planes) {
    out.coplanar_plane_merges =
        mergeCoplanarPlanes(out.primitives, quadric.labels, out.mesh, params.coplanar_planes);
    out.timings.push_back(clock.lap("plane merge"));
  }
  if (params.absorb_plane_fragments) {
    out.fragment_absorptions =
        absorbPlaneFragments(out.primitives, quadric.labels, out.mesh, params.fragments);
    out.timings.push_back(clock.lap("plane fragments"));
  }
  if (params.merge_split_cylinders) {
    out.split_cylinder_merges = mergeSplitCylinders(out.primitives, quadric.labels,
                                                    params.split_cylinders, nullptr, &out.mesh);
  }
  if (params.support.enabled) {
    out.support_refinements =
        refineCylinderSupport(out.primitives, averaged, out.sigma_m, params.support);
    if (params.merge_split_cylinders) {
      // Pieces whose first fits differed (an axis tilted by the occluder's edge) can converge
      // on the same object once each is refit on the pixels its model explains.
      std::vector<std::string> ids_before;
      for (const Primitive& p : out.primitives) ids_before.push_back(p.id);
      std::vector<std::size_t> new_index;
      auto merges = mergeSplitCylinders(out.primitives, quadric.labels, params.split_cylinders,
                                        &new_index, &out.mesh);
      if (!merges.empty()) {
        remapSupport(out.support_refinements, new_index, out.primitives);
        std::unordered_map<std::string, std::string> id_after;
        for (std::size_t j = 0; j < ids_before.size(); ++j)
          id_after[ids_before[j]] = out.primitives[new_index[j]].id;
        for (SplitCylinderMerge& m : out.split_cylinder_merges) m.kept_id = id_after[m.kept_id];
        out.split_cylinder_merges.insert(out.split_cylinder_merges.end(),
                                         std::make_move_iterator(merges.begin()),
                                         std::make_move_iterator(merges.end()));
      }
    }
    out.timings.push_back(clock.lap("support refinement"));
  }
  if (params.torus.enabled) {
    out.bent_cylinders =
        replaceBentCylinders(out.primitives, averaged, out.sigma_m, quadric.labels, params.torus);
    std::vector<std::string> ids_before;
    for (const Primitive& p : out.primitives) ids_before.push_back(p.id);
    out.torus_merges =
        mergeDuplicateTori(out.primitives, averaged, out.sigma_m, quadric.labels, params.torus);
    if (!out.torus_merges.empty()) {
      // The absorbed tori's regions and support reports (indexed by primitive) follow the
      // tori that absorbed them.
      std::unordered_map<std::string, std::size_t> index_of;
      for (std::size_t j = 0; j < out.primitives.size(); ++j) index_of[out.primitives[j].id] = j;
      std::unordered_map<std::string, std::string> kept_of;
      for (const TorusMerge& m : out.torus_merges) {
        kept_of[m.absorbed_id] = m.kept_id;
        const int kept_region = out.primitives[index_of.at(m.kept_id)].region;
        for (int& l : quadric.labels) {
          if (l == m.absorbed_region) l = kept_region;
        }
      }
      std::vector<std::size_t> new_index(ids_before.size());
      for (std::size_t j = 0; j < ids_before.size(); ++j) {
        const auto k = kept_of.find(ids_before[j]);
        new_index[j] = index_of.at(k == kept_of.end() ? ids_before[j] : k->second);
      }
      remapSupport(out.support_refinements, new_index, out.primitives);
    }
    out.torus_decisions =
        findTorusSegments(out.primitives, averaged, out.sigma_m, quadric.labels, params.torus);
    for (const TorusDecision& d : out.torus_decisions) out.torus_segments += d.ok ? 1 : 0;
    out.timings.push_back(clock.lap("torus segments"));
  }
  out.rejected = std::move(extraction.rejected);
  out.segment_labels = quadric.labels;
  for (const SupportRefinement& s : out.support_refinements) {
    if (!s.refit || s.primitive >= out.primitives.size()) continue;
    const int region = out.primitives[s.primitive].region;
    if (region < 0) continue;
    for (const std::size_t i : s.pixels) {
      if (i < out.segment_labels.size()) out.segment_labels[i] = region;
    }
  }
  out.planar_labels = std::move(planar.labels);
  out.quadric_labels = std::move(quadric.labels);
  return out;
}

std::vector<DebugImage> debugImages(const ModelResult& result) {
  std::vector<DebugImage> out;
  const int w = result.smoothed.width;
  const int h = result.smoothed.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  const auto make = [&](const std::string& name) -> RgbImage& {
    out.push_back({name, RgbImage{w, h, std::vector<std::uint8_t>(3 * n, 0)}});
    return out.back().image;
  };
  {
    float lo = std::numeric_limits<float>::infinity();
    float hi = -lo;
    for (float r : result.smoothed.range_m) {
      if (std::isfinite(r)) {
        lo = std::min(lo, r);
        hi = std::max(hi, r);
      }
    }
    RgbImage& img = make("smoothed_range");
    for (std::size_t i = 0; i < n; ++i) {
      const float r = result.smoothed.range_m[i];
      if (!std::isfinite(r)) continue;
      const float t = hi > lo ? (hi - r) / (hi - lo) : 1.0f;
      const auto v = static_cast<std::uint8_t>(40 + 215 * t);
      img.rgb[3 * i] = img.rgb[3 * i + 1] = img.rgb[3 * i + 2] = v;
    }
  }
  {
    RgbImage& img = make("mesh");
    for (std::size_t i = 0; i < n && i < result.mesh.size(); ++i) {
      if (!result.mesh.vertex(i)) continue;
      const int deg = std::popcount(result.mesh.links[i]);
      const auto v = static_cast<std::uint8_t>(30 + 225 * deg / 8);
      img.rgb[3 * i] = v;
      img.rgb[3 * i + 1] = v;
      img.rgb[3 * i + 2] = static_cast<std::uint8_t>(deg == 0 ? 200 : v);
    }
  }
  const auto labels = [&](const std::string& name, const std::vector<int>& lab) {
    RgbImage& img = make(name);
    for (std::size_t i = 0; i < n && i < lab.size(); ++i) {
      const auto c = labelColour(lab[i]);
      img.rgb[3 * i] = c[0];
      img.rgb[3 * i + 1] = c[1];
      img.rgb[3 * i + 2] = c[2];
    }
  };
  labels("planar_regions", result.planar_labels);
  labels("quadric_regions", result.quadric_labels);
  return out;
}

}  // namespace artisan::modeling
