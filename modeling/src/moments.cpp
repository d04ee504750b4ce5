#include "artisan/modeling/moments.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace artisan::modeling {

using Vector10d = Eigen::Matrix<double, 10, 1>;
using Matrix10d = Eigen::Matrix<double, 10, 10>;

Eigen::Matrix3d PlaneMoments::scatter() const {
  if (w <= 0.0) return Eigen::Matrix3d::Zero();
  return ss - s * s.transpose() / w;
}

double smallestEigenvalueSymmetric3(const Eigen::Matrix3d& a) {
  const double p1 = a(0, 1) * a(0, 1) + a(0, 2) * a(0, 2) + a(1, 2) * a(1, 2);
  const double q = a.trace() / 3.0;
  const double d0 = a(0, 0) - q;
  const double d1 = a(1, 1) - q;
  const double d2 = a(2, 2) - q;
  const double p2 = d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1;
  if (p2 <= 0.0) return q;  // a multiple of the identity
  const double p = std::sqrt(p2 / 6.0);
  Eigen::Matrix3d b = a;
  b.diagonal().array() -= q;
  b /= p;
  const double r = std::clamp(b.determinant() / 2.0, -1.0, 1.0);
  const double phi = std::acos(r) / 3.0;
  return q + 2.0 * p * std::cos(phi + 2.0 * std::numbers::pi / 3.0);
}

double smallestEigenvalueSymmetric3(double a00, double a01, double a02, double a11, double a12,
                                    double a22) {
  // det(x I - A) = x^3 - c2 x^2 + c1 x - c0.
  const double m00 = a11 * a22 - a12 * a12;
  const double c2 = a00 + a11 + a22;
  const double c1 = m00 + (a00 * a22 - a02 * a02) + (a00 * a11 - a01 * a01);
  const double c0 = a00 * m00 - a01 * (a01 * a22 - a12 * a02) + a02 * (a01 * a12 - a11 * a02);
  // The coefficients must stand clear of their rounding (about 1e-16 c2^2 and c2^3): for a
  // matrix with a (near) double root at 0, c1 and c0 are rounding noise, their signs say
  // nothing and c0 / c1 below is any number (clang's build met 0.036 for a true 0).
  if (c2 > 0.0 && c1 > 1e-12 * c2 * c2 && c0 > 1e-12 * c2 * c2 * c2) {
    // All roots positive (no sign change in det(-x I - A)): left of the smallest root the
    // polynomial is negative, increasing and concave, so Newton from 0 never overshoots.
    double x = c0 / c1;  // the first step from 0
    for (int iteration = 0; iteration < 12; ++iteration) {
      const double f = ((x - c2) * x + c1) * x - c0;
      const double df = (3.0 * x - 2.0 * c2) * x + c1;
      const double step = -f / df;
      // Converged (or rounding). Convergence is quadratic with a factor below 2 / x, so after a
      // step of at most 1e-8 x the error is at the rounding level.
      if (!(step > 1e-8 * x)) return step > 0.0 ? x + step : x;
      x += step;
    }
  }
  Eigen::Matrix3d a;
  a << a00, a01, a02, a01, a11, a12, a02, a12, a22;
  return smallestEigenvalueSymmetric3(a);
}

double PlaneMoments::fitError() const {
  if (w < 3.0) return 0.0;
  return std::max(0.0, smallestEigenvalueSymmetric3(scatter()));
}

PlaneFit PlaneMoments::fit() const {
  PlaneFit out;
  out.weight = w;
  if (w <= 0.0) return out;
  const Eigen::Vector3d mean = s / w;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(scatter());
  out.normal_F = eig.eigenvectors().col(0).normalized();
  out.offset_m = out.normal_F.dot(mean);
  out.sum_sq_m2 = w < 3.0 ? 0.0 : std::max(0.0, eig.eigenvalues()(0));
  return out;
}

namespace {

Vector10d monomials(const Eigen::Vector3d& p) {
  const double x = p.x();
  const double y = p.y();
  const double z = p.z();
  Vector10d m;
  m << x * x, y * y, z * z, x * y, x * z, y * z, x, y, z, 1.0;
  return m;
}

/// Taubin's gradient moment matrix N = sum grad m grad m', from the degree <= 2 block of M.
Matrix10d taubinMatrix(const Matrix10d& m) {
  const Eigen::Matrix4d l = m.block<4, 4>(6, 6);  // sums over [x y z 1][x y z 1]'
  Eigen::Matrix<double, 10, 4> gx = Eigen::Matrix<double, 10, 4>::Zero();
  Eigen::Matrix<double, 10, 4> gy = Eigen::Matrix<double, 10, 4>::Zero();
  Eigen::Matrix<double, 10, 4> gz = Eigen::Matrix<double, 10, 4>::Zero();
  // d/dx of [x^2 y^2 z^2 xy xz yz x y z 1] = [2x 0 0 y z 0 1 0 0 0], linear in [x y z 1].
  gx(0, 0) = 2;
  gx(3, 1) = 1;
  gx(4, 2) = 1;
  gx(6, 3) = 1;
  gy(1, 1) = 2;
  gy(3, 0) = 1;
  gy(5, 2) = 1;
  gy(7, 3) = 1;
  gz(2, 2) = 2;
  gz(4, 0) = 1;
  gz(5, 1) = 1;
  gz(8, 3) = 1;
  return gx * l * gx.transpose() + gy * l * gy.transpose() + gz * l * gz.transpose();
}

struct LocalFit {
  Vector10d q = Vector10d::Zero();
  double lambda = 0.0;
  bool ok = false;
};

LocalFit solveTaubin(const Matrix10d& m, bool want_vector) {
  LocalFit out;
  const double m99 = m(9, 9);
  if (m99 <= 0.0) return out;
  using Matrix9d = Eigen::Matrix<double, 9, 9>;
  const Eigen::Matrix<double, 9, 1> m9 = m.block<9, 1>(0, 9);
  const Matrix9d reduced = m.topLeftCorner<9, 9>() - m9 * m9.transpose() / m99;
  Matrix9d n = taubinMatrix(m).topLeftCorner<9, 9>();
  const double ridge = 1e-12 * std::max(n.trace(), 1e-300);
  n.diagonal().array() += ridge;
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix9d> eig(
      reduced, n,
      (want_vector ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly) | Eigen::Ax_lBx);
  if (eig.info() != Eigen::Success) return out;
  out.lambda = std::max(0.0, eig.eigenvalues()(0));
  if (want_vector) {
    const Eigen::Matrix<double, 9, 1> u = eig.eigenvectors().col(0);
    out.q.head<9>() = u;
    out.q(9) = -m9.dot(u) / m99;
  }
  out.ok = std::isfinite(out.lambda);
  return out;
}

LocalFit solveQuadraticNorm(const Matrix10d& m, bool want_vector) {
  LocalFit out;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  const Eigen::Matrix4d mll = m.block<4, 4>(6, 6);
  const Eigen::Matrix<double, 4, 6> mlq = m.block<4, 6>(6, 0);
  const Eigen::LDLT<Eigen::Matrix4d> ldlt(mll);
  if (ldlt.info() != Eigen::Success) return out;
  const Eigen::Matrix<double, 4, 6> sol = ldlt.solve(mlq);
  const Matrix6d reduced = m.topLeftCorner<6, 6>() - mlq.transpose() * sol;
  Eigen::Matrix<double, 6, 1> dinv_sqrt;
  dinv_sqrt << 1, 1, 1, std::sqrt(2.0), std::sqrt(2.0), std::sqrt(2.0);
  const Matrix6d scaled = dinv_sqrt.asDiagonal() * reduced * dinv_sqrt.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(
      scaled, want_vector ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return out;
  out.lambda = std::max(0.0, eig.eigenvalues()(0));
  if (want_vector) {
    const Eigen::Matrix<double, 6, 1> u = dinv_sqrt.asDiagonal() * eig.eigenvectors().col(0);
    out.q.head<6>() = u;
    out.q.tail<4>() = -sol * u;
  }
  out.ok = std::isfinite(out.lambda);
  return out;
}

constexpr double kMinQuadricPoints = 9.0;

}  // namespace

void QuadricMoments::add(const Eigen::Vector3d& p_local, double weight) {
  const Vector10d v = monomials(p_local);
  m.selfadjointView<Eigen::Lower>().rankUpdate(v, weight);
  n += weight;
}

double QuadricMoments::fitError(const MomentFrame& frame,
                                QuadricNormalization normalization) const {
  if (n < kMinQuadricPoints) return 0.0;
  const Matrix10d full = m.selfadjointView<Eigen::Lower>();
  const double s2 = frame.scale_m * frame.scale_m;
  if (normalization == QuadricNormalization::kTaubin) {
    const LocalFit f = solveTaubin(full, false);
    return f.ok ? n * f.lambda * s2 : 0.0;
  }
  const LocalFit f = solveQuadraticNorm(full, false);
  return f.ok ? f.lambda * s2 * s2 : 0.0;
}

QuadricFit QuadricMoments::fit(const MomentFrame& frame, QuadricNormalization normalization) const {
  QuadricFit out;
  if (n < kMinQuadricPoints) return out;
  const Matrix10d full = m.selfadjointView<Eigen::Lower>();
  const double s = frame.scale_m;
  const LocalFit f = normalization == QuadricNormalization::kTaubin
                         ? solveTaubin(full, true)
                         : solveQuadraticNorm(full, true);
  if (!f.ok) return out;
  out.error = normalization == QuadricNormalization::kTaubin ? n * f.lambda * s * s
                                                             : f.lambda * s * s * s * s;
  // Local quadric x_l'A x_l + b'x_l + c with x_l = (x - o)/s, back to F.
  const Vector10d& q = f.q;
  const Eigen::Matrix3d a = quadricMatrix(q);
  const Eigen::Vector3d b = quadricLinear(q);
  const Eigen::Vector3d& o = frame.origin_F;
  const Eigen::Matrix3d a_f = a / (s * s);
  const Eigen::Vector3d b_f = -2.0 * a_f * o + b / s;
  const double c_f = o.dot(a_f * o) - b.dot(o) / s + q(9);
  Vector10d qf;
  qf << a_f(0, 0), a_f(1, 1), a_f(2, 2), 2 * a_f(0, 1), 2 * a_f(0, 2), 2 * a_f(1, 2), b_f.x(),
      b_f.y(), b_f.z(), c_f;
  // Normalise so the quadratic part has unit norm.
  // A (near) plane has no quadratic part: then normalise the whole vector instead.
  const double quad_norm =
      std::sqrt(qf.head<3>().squaredNorm() + qf.segment<3>(3).squaredNorm() / 2);
  const double full_norm = qf.head<9>().norm();
  const double norm = quad_norm > 1e-9 * full_norm ? quad_norm : full_norm;
  if (norm > 0.0 && std::isfinite(norm)) qf /= norm;
  out.coefficients_F = qf;
  out.ok = qf.allFinite();
  return out;
}

double evaluateQuadric(const Vector10d& q, const Eigen::Vector3d& p, Eigen::Vector3d* gradient) {
  const double x = p.x();
  const double y = p.y();
  const double z = p.z();
  if (gradient != nullptr) {
    *gradient << 2 * q(0) * x + q(3) * y + q(4) * z + q(6),
        2 * q(1) * y + q(3) * x + q(5) * z + q(7), 2 * q(2) * z + q(4) * x + q(5) * y + q(8);
  }
  return q(0) * x * x + q(1) * y * y + q(2) * z * z + q(3) * x * y + q(4) * x * z + q(5) * y * z +
         q(6) * x + q(7) * y + q(8) * z + q(9);
}

QuadricFit fitQuadric(const std::vector<Eigen::Vector3d>& points_F,
                      QuadricNormalization normalization) {
  const std::size_t n = points_F.size();
  if (n < 9) return {};
  const MomentFrame frame = centredFrame(
      [&](const auto& f) {
        for (const auto& p : points_F) f(p);
      },
      1e-9);
  QuadricMoments qm;
  for (const auto& p : points_F) qm.add(frame.toLocal(p));
  return qm.fit(frame, normalization);
}

Eigen::Matrix3d quadricMatrix(const Eigen::Matrix<double, 10, 1>& q) {
  Eigen::Matrix3d a;
  a << q(0), q(3) / 2, q(4) / 2, q(3) / 2, q(1), q(5) / 2, q(4) / 2, q(5) / 2, q(2);
  return a;
}

Eigen::Vector3d quadricLinear(const Eigen::Matrix<double, 10, 1>& q) { return {q(6), q(7), q(8)}; }

}  // namespace artisan::modeling
