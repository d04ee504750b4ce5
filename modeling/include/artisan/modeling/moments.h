#pragma once
/// @file
/// Accumulated moments for O(1) region merging (Faugeras and Hebert 1986): a plane's
/// weighted sum and scatter matrix, and a quadric's 10x10 moment matrix of the monomial vector.
/// Merging two regions adds their moments; the fit of the union follows from the sum alone.
///
/// Points are expressed relative to a `MomentFrame` (a reference point and a length scale) that
/// every region of one segmentation shares, so degree-4 sums stay well conditioned.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace artisan::modeling {

/// p_local = (p_F - origin_F) / scale_m. Shared by all regions that are ever merged together.
struct MomentFrame {
  Eigen::Vector3d origin_F = Eigen::Vector3d::Zero();
  double scale_m = 1.0;  ///< > 0
  [[nodiscard]] Eigen::Vector3d toLocal(const Eigen::Vector3d& p_F) const {
    return (p_F - origin_F) / scale_m;
  }
};

/// The frame centred on a point set's centroid and scaled by the points' RMS distance from it
/// (at least `min_scale_m`; origin 0 and scale 1 for no points): the conditioning frame of the
/// quadric moments. `for_each_point(f)` calls f(p_F) once per point, and is called twice.
template <typename ForEachPoint>
MomentFrame centredFrame(const ForEachPoint& for_each_point, double min_scale_m = 1e-6) {
  MomentFrame frame;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double count = 0;
  for_each_point([&](const Eigen::Vector3d& p_F) {
    sum += p_F;
    count += 1;
  });
  if (count == 0) return frame;
  frame.origin_F = sum / count;
  double ss = 0;
  for_each_point([&](const Eigen::Vector3d& p_F) { ss += (p_F - frame.origin_F).squaredNorm(); });
  frame.scale_m = std::max(std::sqrt(ss / count), min_scale_m);
  return frame;
}

/// A least-squares plane: unit normal n and offset d with n.p = d, in frame F.
struct PlaneFit {
  Eigen::Vector3d normal_F{0, 0, 1};
  double offset_m = 0.0;
  /// Sum of weighted squared orthogonal distances (m^2). 0 for fewer than 3 points' weight.
  double sum_sq_m2 = 0.0;
  double weight = 0.0;
};

/// Weighted first and second moments of a point set, in the points' own units (metres in F).
/// Plane moments are numerically fine in metres; callers may subtract a reference point.
struct PlaneMoments {
  double w = 0.0;                                ///< total weight (number of points)
  Eigen::Vector3d s = Eigen::Vector3d::Zero();   ///< sum of w p
  Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();  ///< sum of w p p'

  void add(const Eigen::Vector3d& p, double weight = 1.0) {
    w += weight;
    s += weight * p;
    ss.noalias() += weight * p * p.transpose();
  }
  PlaneMoments& operator+=(const PlaneMoments& o) {
    w += o.w;
    s += o.s;
    ss += o.ss;
    return *this;
  }
  friend PlaneMoments operator+(PlaneMoments a, const PlaneMoments& b) { return a += b; }

  /// Centred scatter matrix sum w (p - mean)(p - mean)'.
  [[nodiscard]] Eigen::Matrix3d scatter() const;
  /// Least-squares plane fit error: smallest eigenvalue of the scatter matrix (m^2). 0 when the
  /// weight is below 3 (any plane fits).
  [[nodiscard]] double fitError() const;
  /// The full plane fit (normal sign arbitrary; callers orient it).
  [[nodiscard]] PlaneFit fit() const;
};

/// Smallest eigenvalue of a symmetric 3x3 matrix, closed form (Smith 1961), no eigenvectors.
double smallestEigenvalueSymmetric3(const Eigen::Matrix3d& a);

/// The same from the upper triangle, without acos/cos where it can: Newton's method on the
/// characteristic polynomial from 0, which rises monotonically to the smallest root when the
/// matrix is positive definite (every scatter matrix of a region with a plane fit error), in 3
/// to 6 steps when that root is well separated; the closed form otherwise (indefinite or near
/// double smallest root). Agrees with the closed form to rounding (about 1e-16 of the norm).
double smallestEigenvalueSymmetric3(double a00, double a01, double a02, double a11, double a12,
                                    double a22);

/// How the algebraic quadric fit is normalised (the constraint that removes the trivial zero).
enum class QuadricNormalization {
  /// Taubin (1991): minimise sum Q^2 / sum |grad Q|^2. The error approximates the sum of
  /// squared geometric distances (m^2), so thresholds can be stated in noise units.
  kTaubin,
  /// Faugeras and Hebert's era: the quadratic part has unit Frobenius norm
  /// (a^2+b^2+c^2+(d^2+e^2+f^2)/2 = 1). Invariant to rotation and translation; the error is
  /// algebraic, not geometric.
  kQuadraticNorm,
};

/// Q(x) = a x^2 + b y^2 + c z^2 + d xy + e xz + f yz + g x + h y + i z + j in the paper's
/// coefficient order (eq. 2), expressed in frame F (metres).
struct QuadricFit {
  Eigen::Matrix<double, 10, 1> coefficients_F = Eigen::Matrix<double, 10, 1>::Zero();
  /// Fit error. kTaubin: n * (sum Q^2 / sum |grad Q|^2), approximately the sum of squared
  /// distances, m^2. kQuadraticNorm: sum Q^2 (algebraic units).
  double error = 0.0;
  bool ok = false;  ///< false when too few points or the system is degenerate
};

/// The 10x10 moment matrix M = sum m(p) m(p)' of the monomial vector
/// m = [x^2 y^2 z^2 xy xz yz x y z 1] of local coordinates (see MomentFrame).
struct QuadricMoments {
  /// Lower triangle only (the upper triangle is not maintained).
  Eigen::Matrix<double, 10, 10> m = Eigen::Matrix<double, 10, 10>::Zero();
  double n = 0.0;

  void add(const Eigen::Vector3d& p_local, double weight = 1.0);
  QuadricMoments& operator+=(const QuadricMoments& o) {
    m += o.m;
    n += o.n;
    return *this;
  }
  friend QuadricMoments operator+(QuadricMoments a, const QuadricMoments& b) { return a += b; }

  /// Fits a general quadric to the accumulated points; coefficients are converted from the
  /// local frame back to F. Needs n >= 9 points; returns ok = false otherwise.
  [[nodiscard]] QuadricFit fit(const MomentFrame& frame, QuadricNormalization normalization) const;
  /// Error only, in F units (m^2 for kTaubin) without the conversion: for link weights.
  [[nodiscard]] double fitError(const MomentFrame& frame, QuadricNormalization normalization) const;
};

/// A general quadric fitted to `points_F` in a frame centred on their centroid and scaled by
/// their RMS spread (for conditioning); coefficients in F. ok = false with fewer than 9 points.
QuadricFit fitQuadric(const std::vector<Eigen::Vector3d>& points_F,
                      QuadricNormalization normalization);

/// Q(x) = x' A x + b' x + c: the symmetric 3x3 part A and the linear part b of coefficients q
/// ([x^2 y^2 z^2 xy xz yz x y z 1]).
Eigen::Matrix3d quadricMatrix(const Eigen::Matrix<double, 10, 1>& q);
Eigen::Vector3d quadricLinear(const Eigen::Matrix<double, 10, 1>& q);

/// Evaluates Q at p and its gradient.
double evaluateQuadric(const Eigen::Matrix<double, 10, 1>& q, const Eigen::Vector3d& p,
                       Eigen::Vector3d* gradient = nullptr);

}  // namespace artisan::modeling
