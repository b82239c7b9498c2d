// The conjugate gradient's fused vector passes (engine/physics/cg_kernels): the same update as
// the textbook one, and sums in four fixed lanes, so that the baseline and AVX2 copies (and any
// CPU) give the same bits.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>

#include "engine/physics/cg_kernels.h"

namespace shearlab {
namespace {

Eigen::VectorXd randomVector(std::mt19937_64& rng, Eigen::Index n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

// Element i goes to lane i mod 4, in order; the lanes add pairwise.
double fourLaneDot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double lane[4] = {0, 0, 0, 0};
  for (Eigen::Index i = 0; i < a.size(); ++i) lane[i % 4] += a[i] * b[i];
  return (lane[0] + lane[1]) + (lane[2] + lane[3]);
}

TEST(CgKernels, SumsAreTakenInFourFixedLanes) {
  std::mt19937_64 rng(3);
  for (Eigen::Index n : {0, 1, 3, 4, 5, 8, 11, 1001}) {
    const Eigen::VectorXd a = randomVector(rng, n), b = randomVector(rng, n);
    EXPECT_EQ(dotProduct(a.data(), b.data(), size_t(n)), fourLaneDot(a, b)) << n;
    EXPECT_NEAR(dotProduct(a.data(), b.data(), size_t(n)), a.dot(b), 1e-13 * (1 + n)) << n;
  }
}

TEST(CgKernels, AdvanceAndNewDirectionAreOneConjugateGradientUpdate) {
  std::mt19937_64 rng(5);
  for (Eigen::Index n : {1, 6, 7, 3001}) {
    const Eigen::VectorXd d = randomVector(rng, n), q = randomVector(rng, n);
    const Eigen::VectorXd invDiag = randomVector(rng, n).cwiseAbs().array() + 0.5;
    Eigen::VectorXd u = randomVector(rng, n), r = randomVector(rng, n);
    const double alpha = 0.37, beta = 0.61;
    const Eigen::VectorXd uExpected = u + alpha * d, rExpected = r - alpha * q;
    const CgResidualSums sums =
        cgAdvance(alpha, d.data(), q.data(), invDiag.data(), u.data(), r.data(), size_t(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      EXPECT_DOUBLE_EQ(u[i], uExpected[i]);
      EXPECT_DOUBLE_EQ(r[i], rExpected[i]);
    }
    const Eigen::VectorXd z = invDiag.cwiseProduct(r);
    EXPECT_EQ(sums.rr, fourLaneDot(r, r));
    EXPECT_EQ(sums.rz, fourLaneDot(r, z));
    EXPECT_NEAR(sums.rz, r.dot(z), 1e-12 * sums.rz);

    Eigen::VectorXd direction = d;
    cgNewDirection(beta, invDiag.data(), r.data(), direction.data(), size_t(n));
    for (Eigen::Index i = 0; i < n; ++i) EXPECT_DOUBLE_EQ(direction[i], z[i] + beta * d[i]);
  }
}

}  // namespace
}  // namespace shearlab
