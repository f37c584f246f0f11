#pragma once
// Comparisons of Eigen matrices and transforms for the test suites that print
// both operands and the norm of their difference when they fail (a bare
// EXPECT_TRUE(a.isApprox(b)) prints only "false").
//
//   EXPECT_TRUE(IsApprox(X_WC, expected, 1e-14));  // Eigen's isApprox, relative
//   EXPECT_TRUE(MaxAbsDiffWithin(a, b, 1e-12));    // absolute, per coefficient
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <sstream>
#include <string>

namespace grasp::testing {

namespace internal {

template <typename Derived>
auto AsMatrix(const Eigen::MatrixBase<Derived>& m) {
  return m.eval();
}
template <typename Derived>
auto AsMatrix(const Eigen::ArrayBase<Derived>& a) {
  return a.matrix().eval();
}
template <typename Scalar, int Dim, int Mode, int Options>
auto AsMatrix(const Eigen::Transform<Scalar, Dim, Mode, Options>& X) {
  return X.matrix().eval();
}

template <typename A, typename B>
::testing::AssertionResult Describe(bool ok, const A& a, const B& b, const std::string& criterion) {
  const Eigen::IOFormat format(Eigen::FullPrecision, 0, ", ", "\n", "  [", "]");
  std::ostringstream text;
  text << "a =\n"
       << a.format(format) << "\nb =\n"
       << b.format(format) << "\n|a - b| = " << (a - b).norm()
       << ", max |a_ij - b_ij| = " << (a - b).cwiseAbs().maxCoeff() << "; " << criterion;
  return (ok ? ::testing::AssertionSuccess() : ::testing::AssertionFailure()) << text.str();
}

inline std::string Number(double x) {
  std::ostringstream text;
  text << x;
  return text.str();
}

}  // namespace internal

/// Eigen's a.isApprox(b, precision) — |a - b| <= precision · min(|a|, |b|) in the
/// Frobenius norm — for matrices, vectors, arrays and transforms (their matrix()).
template <typename A, typename B>
::testing::AssertionResult IsApprox(const A& a, const B& b,
                                    double precision = Eigen::NumTraits<double>::dummy_precision()) {
  const auto ma = internal::AsMatrix(a);
  const auto mb = internal::AsMatrix(b);
  return internal::Describe(ma.isApprox(mb, precision), ma, mb,
                            "expected |a - b| <= " + internal::Number(precision) + " * min(|a|, |b|)");
}

/// Every coefficient of a and b within `tolerance` of each other.
template <typename A, typename B>
::testing::AssertionResult MaxAbsDiffWithin(const A& a, const B& b, double tolerance) {
  const auto ma = internal::AsMatrix(a);
  const auto mb = internal::AsMatrix(b);
  return internal::Describe((ma - mb).cwiseAbs().maxCoeff() <= tolerance, ma, mb,
                            "expected max |a_ij - b_ij| <= " + internal::Number(tolerance));
}

/// a and b exactly equal, coefficient by coefficient.
template <typename A, typename B>
::testing::AssertionResult ExactlyEqual(const A& a, const B& b) {
  const auto ma = internal::AsMatrix(a);
  const auto mb = internal::AsMatrix(b);
  return internal::Describe(ma == mb, ma, mb, "expected exact equality");
}

}  // namespace grasp::testing
