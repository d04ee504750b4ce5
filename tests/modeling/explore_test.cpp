#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "artisan/modeling/reconstruct.h"
#include "testbed.h"

namespace artisan::modeling {
TEST(Explore, Testbed) {
  auto tb = testing::makeTestbed(0.06);
  auto frames = testing::scanFrames(tb.scene, tb.scanner, 16, 1);
  ReconstructionParams params;
  if (const char* e = std::getenv("NA"))
    params.quadric.max_boundary_normal_angle_rad = std::atof(e);
  if (const char* e = std::getenv("QT")) params.quadric.merge_threshold_sigma2 = std::atof(e);
  if (const char* e = std::getenv("PT")) params.planar.merge_threshold_sigma2 = std::atof(e);
  if (std::getenv("QN")) params.extraction.normalization = QuadricNormalization::kQuadraticNorm;
  ModelResult r = reconstruct(frames, params);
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
#include <random>
namespace artisan::modeling {
std::vector<Eigen::Vector3d> pipePts(double radius, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  const Eigen::Vector3d c(5.0, 0.0, 0.0);
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  std::vector<Eigen::Vector3d> pts;
  const double step = 0.0041;
  for (double el = -0.03; el <= 0.03; el += step)
    for (double az = -0.04; az <= 0.04; az += step) {
      const Eigen::Vector3d d =
          Eigen::Vector3d(std::cos(el) * std::cos(az), std::sin(az), std::sin(el)).normalized();
      const Eigen::Vector3d dp = d - d.dot(axis) * axis;
      const Eigen::Vector3d wp = -c + c.dot(axis) * axis;
      const double a = dp.squaredNorm(), b = 2 * wp.dot(dp),
                   cc = wp.squaredNorm() - radius * radius, disc = b * b - 4 * a * cc;
      if (disc < 0) continue;
      pts.push_back(((-b - std::sqrt(disc)) / (2 * a) + noise(rng)) * d);
    }
  return pts;
}
TEST(Explore, Bias) {
  for (double R : {0.048, 0.08, 0.13})
    for (auto mode : {CylinderRefinement::kOrthogonal, CylinderRefinement::kAlongRay}) {
      double sum = 0, sumq = 0;
      int n = 0, nq = 0;
      double ss = 0;
      for (unsigned seed = 0; seed < 40; ++seed) {
        auto pts = pipePts(R, 0.015, seed);
        ExtractionParams p;
        p.refinement = mode;
        auto f = fitCylinder(pts, Eigen::Vector3d::Zero(), 0.015, p);
        if (!f.ok) continue;
        sum += f.cylinder.radius_m;
        ++n;
        ss += f.sigma_radius_m;
        if (std::isfinite(f.cylinder.radius_quadric_m)) {
          sumq += f.cylinder.radius_quadric_m;
          ++nq;
        }
      }
      std::printf("R %.3f mode %d: mean r %.4f (n=%d) mean sigma %.4f, mean rq %.4f (n=%d)\n", R,
                  (int)mode, sum / n, n, ss / n, sumq / std::max(nq, 1), nq);
    }
}
}  // namespace artisan::modeling
