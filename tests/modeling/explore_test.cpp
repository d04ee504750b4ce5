#include <gtest/gtest.h>

#include <cstdio>

#include "artisan/modeling/reconstruct.h"
#include "testbed.h"

namespace artisan::modeling {
TEST(Explore, Testbed) {
  auto tb = testing::makeTestbed(0.06);
  auto frames = testing::scanFrames(tb.scene, tb.scanner, 16, 1);
  ModelResult r = reconstruct(frames, {});
  std::printf("sigma %.4f smoothed %.4f verts %zu edges %zu planar %zu quadric %zu\n", r.sigma_m,
              r.sigma_smoothed_m, r.mesh_vertices, r.mesh_edges, r.planar_regions,
              r.quadric_regions);
  for (auto& t : r.timings) std::printf("  %s %.1f ms\n", t.stage.c_str(), t.seconds * 1e3);
  for (auto& p : r.primitives) {
    if (auto* c = std::get_if<CylinderPrimitive>(&p.shape))
      std::printf("%s r=%.4f rq=%.4f axis %.2f %.2f %.2f pt %.2f %.2f %.2f n=%zu rms=%.4f\n",
                  p.id.c_str(), c->radius_m, c->radius_quadric_m, c->axis_direction_F.x(),
                  c->axis_direction_F.y(), c->axis_direction_F.z(), c->axis_point_F.x(),
                  c->axis_point_F.y(), c->axis_point_F.z(), p.point_count, p.fit_rms_m);
    else if (auto* pl = std::get_if<PlanePrimitive>(&p.shape))
      std::printf("%s n=%.3f %.3f %.3f d=%.3f pts=%zu rms=%.4f\n", p.id.c_str(), pl->normal_F.x(),
                  pl->normal_F.y(), pl->normal_F.z(), pl->offset_m, p.point_count, p.fit_rms_m);
    else
      std::printf("%s quadric pts=%zu rms=%.4f\n", p.id.c_str(), p.point_count, p.fit_rms_m);
  }
  for (auto& j : r.rejected)
    if (j.point_count > 40)
      std::printf("rej %d %s %s (%zu)\n", j.region, j.kind.c_str(), j.reason.c_str(),
                  j.point_count);
}
}  // namespace artisan::modeling
namespace artisan::modeling {
TEST(Explore, Stages) {
  auto tb = testing::makeTestbed(0.06);
  auto frames = testing::scanFrames(tb.scene, tb.scanner, 16, 1);
  ReconstructionParams params;
  PixelRect roi = resolveRoi(params.roi, 256, 256);
  RangeImage avg = averageFrames(frames, roi, params.averaging);
  double sigma = estimateRangeNoise(avg, params.noise).sigma_m;
  RangeImage sm = smoothRange(avg, sigma, params.smoothing);
  GridMesh mesh = buildMesh(sm, sigma, params.mesh);
  PlanarSegmentation ps = segmentPlanes(mesh, params.planar);
  MomentFrame frame;
  frame.origin_F = Eigen::Vector3d(5.5, 0, 0);
  for (size_t k = 0; k < ps.regions.size(); ++k) {
    auto& r = ps.regions[k];
    if (r.count < 12) continue;
    QuadricMoments qm;
    for (size_t i = 0; i < mesh.size(); ++i)
      if (ps.labels[i] == (int)k) qm.add(frame.toLocal(mesh.p_FP[i]));
    std::printf("planar %zu n=%zu rms=%.4f Eplane/s2=%.1f Equad/s2=%.1f normal %.2f %.2f %.2f\n", k,
                r.count, r.rms_m, r.plane.sum_sq_m2 / (sigma * sigma),
                qm.fitError(frame, QuadricNormalization::kTaubin) / (sigma * sigma),
                r.plane.normal_F.x(), r.plane.normal_F.y(), r.plane.normal_F.z());
  }
  QuadricSegmentation qs = segmentQuadrics(mesh, ps, params.quadric);
  std::printf("quadric merges %zu rejected-by-boundary %zu\n", qs.merges,
              qs.links_rejected_by_boundary);
}
}  // namespace artisan::modeling
