#include "artisan/twin/observed_space.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>

#include "artisan/common/error.h"
#include "artisan/twin/collision_world.h"

namespace artisan::twin {
namespace {

/// A pinhole-like view from p_WS looking along `forward` (up about +z), n x n rays over
/// +-half_fov_rad in tangent space, each ray's range from `hit(origin, direction)` (NaN: no
/// return).
modeling::RangeImage view(const Eigen::Vector3d& p_WS, const Eigen::Vector3d& forward, int n,
                          double half_fov_rad,
                          const std::function<double(const Eigen::Vector3d&)>& hit,
                          double roll_rad = 0.0) {
  modeling::RangeImage image;
  image.width = n;
  image.height = n;
  image.p_FS = p_WS;
  const Eigen::Vector3d f = forward.normalized();
  const Eigen::Vector3d hint =
      std::abs(f.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  Eigen::Vector3d right = f.cross(hint).normalized();
  Eigen::Vector3d up = right.cross(f);
  const Eigen::AngleAxisd roll(roll_rad, f);
  right = roll * right;
  up = roll * up;
  const double t = std::tan(half_fov_rad);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const double u = t * (2.0 * c / (n - 1) - 1.0);
      const double v = t * (1.0 - 2.0 * r / (n - 1));
      const Eigen::Vector3d d = (f + u * right + v * up).normalized();
      image.ray_F.push_back(d.cast<float>());
      image.range_m.push_back(static_cast<float>(hit(d)));
    }
  }
  return image;
}

/// Range along unit direction d from p to the plane x = x_wall (NaN when it does not reach).
double toPlaneX(const Eigen::Vector3d& p, const Eigen::Vector3d& d, double x_wall) {
  return d.x() > 1e-9 ? (x_wall - p.x()) / d.x() : std::nan("");
}

// The sensor at the origin looking along +x at a wall 5 m away, 60 degrees of view, 128 x 128
// rays (8 mrad apart), 1 cm range noise (3 cm margin).
struct WallView {
  Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();
  ObservedSpace space;
  explicit WallView(double roll_rad = 0.0) {
    space.addView(view(
                      p_WS, Eigen::Vector3d::UnitX(), 128, 0.5236,
                      [&](const Eigen::Vector3d& d) { return toPlaneX(p_WS, d, 5.0); }, roll_rad),
                  0.01);
  }
};

TEST(ObservedSpace, FreeBetweenTheSensorAndTheWallOnly) {
  const WallView w;
  EXPECT_EQ(w.space.views(), 1u);
  EXPECT_TRUE(w.space.ballObserved({2.0, 0.0, 0.0}, 0.1));
  EXPECT_TRUE(w.space.ballObserved({4.8, 0.5, -0.5}, 0.1));  // 10 cm in front of the wall
  // Touching the wall, within its margin of it, or behind it: not observed empty.
  EXPECT_FALSE(w.space.ballObserved({4.95, 0.0, 0.0}, 0.1));
  EXPECT_FALSE(w.space.ballObserved({4.88, 0.0, 0.0}, 0.1));  // 2 cm off, under the 3 cm margin
  EXPECT_FALSE(w.space.ballObserved({6.0, 0.0, 0.0}, 0.1));
  // Outside the field of view (45 degrees off the axis, 30 of view each way), across its edge,
  // behind the sensor, or holding the sensor.
  EXPECT_FALSE(w.space.ballObserved({2.0, 2.0, 0.0}, 0.1));
  EXPECT_FALSE(w.space.ballObserved({2.0, 2.0 * std::tan(0.5236), 0.0}, 0.1));
  EXPECT_FALSE(w.space.ballObserved({-1.0, 0.0, 0.0}, 0.1));
  EXPECT_FALSE(w.space.ballObserved({0.05, 0.0, 0.0}, 0.1));
}

TEST(ObservedSpace, NoHolesBetweenPixelsOfATiltedGrid) {
  // Rolled 20 degrees about the view axis: the pixel grid is not aligned with azimuth and
  // elevation, and every ball well inside the view and in front of the wall is still observed.
  const WallView w(0.35);
  int tested = 0;
  for (double y = -1.2; y <= 1.2; y += 0.1) {
    for (double z = -1.2; z <= 1.2; z += 0.1) {
      for (double x : {1.5, 3.0, 4.5}) {
        const Eigen::Vector3d c(x, y * x / 4.5, z * x / 4.5);
        EXPECT_TRUE(w.space.ballObserved(c, 0.02)) << c.transpose();
        ++tested;
      }
    }
  }
  EXPECT_GT(tested, 1000);
}

TEST(ObservedSpace, HiddenBehindAnOccluder) {
  // A panel at x = 2 over y, z in [-0.3, 0.3] in front of the wall: its shadow is unseen.
  const Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();
  ObservedSpace space;
  space.addView(view(p_WS, Eigen::Vector3d::UnitX(), 128, 0.5236,
                     [&](const Eigen::Vector3d& d) {
                       const double t = toPlaneX(p_WS, d, 2.0);
                       const Eigen::Vector3d p = t * d;
                       if (std::abs(p.y()) <= 0.3 && std::abs(p.z()) <= 0.3) return t;
                       return toPlaneX(p_WS, d, 5.0);
                     }),
                0.01);
  EXPECT_TRUE(space.ballObserved({1.5, 0.0, 0.0}, 0.1));   // in front of the panel
  EXPECT_FALSE(space.ballObserved({3.0, 0.0, 0.0}, 0.1));  // in its shadow
  EXPECT_TRUE(space.ballObserved({3.0, 1.0, 0.0}, 0.1));   // beside the shadow
  // A capsule from beside the shadow into it: part of it unseen.
  EXPECT_FALSE(space.capsuleObserved({{2.5, 1.0, 0.0}, {3.5, 0.0, 0.0}, 0.05}));
  EXPECT_TRUE(space.capsuleObserved({{2.5, 1.0, 0.0}, {3.5, 1.0, 0.0}, 0.05}));
  const Capsule capsules[] = {{{2.5, 1.0, 0.0}, {3.5, 1.0, 0.0}, 0.05},
                              {{2.5, 1.0, 0.0}, {3.5, 0.0, 0.0}, 0.05}};
  EXPECT_EQ(space.firstUnobserved(capsules), std::optional<std::size_t>(1));

  // A second view from the side sees into the first one's shadow.
  const Eigen::Vector3d p_side(3.0, -4.0, 0.0);
  space.addView(view(p_side, Eigen::Vector3d::UnitY(), 128, 0.5236,
                     [&](const Eigen::Vector3d& d) {
                       return d.y() > 1e-9 ? (3.0 - p_side.y()) / d.y() : std::nan("");
                     }),
                0.01);
  EXPECT_EQ(space.views(), 2u);
  EXPECT_TRUE(space.ballObserved({3.0, 0.0, 0.0}, 0.1));
  EXPECT_FALSE(space.ballObserved({3.0, 3.5, 0.0}, 0.1));  // behind the side view's wall
}

TEST(ObservedSpace, ARayWithoutReturnIsUnknownAlongIt) {
  // The rays within `hole_rad` of the axis returned nothing (a dropout; a dark or sub-pixel
  // object in front of the wall would look the same): what lies along them is unknown, even
  // for one pixel among returns, while balls beside them stay observed.
  const Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();
  for (const double hole_rad : {0.035, 0.007}) {  // 9 x 9 pixels; the 2 x 2 about the axis
    SCOPED_TRACE(hole_rad);
    ObservedSpace space;
    space.addView(view(p_WS, Eigen::Vector3d::UnitX(), 128, 0.5236,
                       [&](const Eigen::Vector3d& d) {
                         if (std::acos(std::min(1.0, d.x())) < hole_rad) return std::nan("");
                         return toPlaneX(p_WS, d, 5.0);
                       }),
                  0.01);
    EXPECT_FALSE(space.ballObserved({2.0, 0.0, 0.0}, 0.01));
    EXPECT_TRUE(space.ballObserved({2.0, 0.3, 0.0}, 0.01));
  }
}

TEST(ObservedSpace, BadInputThrowsWithTheValue) {
  const auto wall = [](const Eigen::Vector3d& d) { return toPlaneX({0, 0, 0}, d, 5.0); };
  const modeling::RangeImage image = view({0, 0, 0}, Eigen::Vector3d::UnitX(), 16, 0.5, wall);
  ObservedSpace space;
  ObservedSpaceParams bad;
  bad.bin_px = 0.0;
  EXPECT_THROW(space.addView(image, 0.01, bad), Error);
  bad = {};
  bad.range_margin_sigmas = -1.0;
  EXPECT_THROW(space.addView(image, 0.01, bad), Error);
  EXPECT_THROW(space.addView(image, std::nan(""), {}), Error);
  try {
    space.addView(image, -0.5, {});
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("-0.5"), std::string::npos) << e.what();
  }
  // No return at all, or rays over more than a hemisphere (a 200 degree view).
  EXPECT_THROW(space.addView(view({0, 0, 0}, Eigen::Vector3d::UnitX(), 16, 0.5,
                                  [](const Eigen::Vector3d&) { return std::nan(""); }),
                             0.01, {}),
               Error);
  modeling::RangeImage wide = image;
  wide.ray_F.front() = -wide.ray_F.back();
  EXPECT_THROW(space.addView(wide, 0.01, {}), Error);
  EXPECT_EQ(space.views(), 0u);
  EXPECT_FALSE(space.ballObserved({2.0, 0.0, 0.0}, 0.1));  // no view: nothing observed
  EXPECT_THROW((void)space.ballObserved({std::nan(""), 0.0, 0.0}, 0.1), Error);
  // A capsule of 1 km and 1 mm would be 10^6 balls: refused rather than left to run.
  EXPECT_THROW((void)space.capsuleObserved({{0, 0, 0}, {1000, 0, 0}, 0.001}), Error);
}

}  // namespace
}  // namespace artisan::twin
