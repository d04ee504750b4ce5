#pragma once
/// @file
/// Small helpers shared by the modeling library's sources (internal, not installed).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <unsupported/Eigen/NumericalDiff>
#include <vector>

namespace artisan::modeling::detail {

/// A value with 3 significant digits, for result reasons ("rms 0.0123 m").
inline std::string format(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

/// A band figure at `x`: linear between the bands' centres `at` (ascending), the end bands'
/// values beyond them, `fallback` when there are no bands.
inline double interpolateBands(const std::vector<double>& at, const std::vector<double>& value,
                               double fallback, double x) {
  if (at.empty()) return fallback;
  if (x <= at.front()) return value.front();
  if (x >= at.back()) return value.back();
  const auto it = std::upper_bound(at.begin(), at.end(), x);
  const auto k = static_cast<std::size_t>(it - at.begin());
  const double t = (x - at[k - 1]) / (at[k] - at[k - 1]);
  return value[k - 1] + t * (value[k] - value[k - 1]);
}

/// Any unit vector perpendicular to `a` (a need not be unit; nonzero).
inline Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& a) {
  const Eigen::Vector3d t =
      std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return a.cross(t).normalized();
}

/// The types Eigen's unsupported LevenbergMarquardt and NumericalDiff expect of a functor
/// (dynamic parameter and residual counts); each fit's functor derives from it.
struct LmFunctor {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
};

/// The covariance of a least-squares fit of N parameters at its optimum x: s^2 (J'J)^-1, with
/// J the central-difference Jacobian of `functor` (an Eigen LM functor) at x, f its residuals
/// there and s^2 = |f|^2 / max(1, wsum - N) (wsum: the sum of the final weights).
template <int N>
struct FitCovariance {
  Eigen::Matrix<double, N, N> covariance;
  double s2 = 0.0;  ///< the residual variance per degree of freedom
};
/// nullopt when J'J is singular (degenerate geometry).
template <int N, typename Functor>
std::optional<FitCovariance<N>> fitCovariance(const Functor& functor, const Eigen::VectorXd& x,
                                              const Eigen::VectorXd& f, double wsum) {
  Eigen::NumericalDiff<Functor, Eigen::Central> numeric(functor);
  Eigen::MatrixXd jac(f.size(), N);
  numeric.df(x, jac);
  const double s2 = f.squaredNorm() / std::max(1.0, wsum - N);
  const Eigen::Matrix<double, N, N> jtj = jac.transpose() * jac;
  Eigen::FullPivLU<Eigen::Matrix<double, N, N>> lu(jtj);
  if (!lu.isInvertible()) return std::nullopt;
  return FitCovariance<N>{s2 * lu.inverse(), s2};
}

}  // namespace artisan::modeling::detail
