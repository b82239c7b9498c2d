// The conjugate gradient's fused vector passes (engine/physics/cg_kernels): the same update as
// the textbook one, sums in four fixed lanes, and the AVX2 copy giving the baseline's bits, so
// that a run does not depend on the CPU it ran on.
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

TEST(CgKernels, SumsAreTheTextbookOnesToRounding) {
  std::mt19937_64 rng(3);
  for (const CgKernels* k : {&baselineCgKernels(), avx2CgKernels()}) {
    if (!k) continue;
    for (Eigen::Index n : {0, 1, 3, 4, 5, 8, 11, 1001}) {
      const Eigen::VectorXd a = randomVector(rng, n), b = randomVector(rng, n);
      EXPECT_NEAR(k->dot(a.data(), b.data(), size_t(n)), a.dot(b), 1e-13 * (1 + n)) << n;
    }
  }
}

TEST(CgKernels, AdvanceAndNewDirectionAreOneConjugateGradientUpdate) {
  std::mt19937_64 rng(5);
  const CgKernels& k = cgKernels();
  for (Eigen::Index n : {1, 6, 7, 3001}) {
    const Eigen::VectorXd d = randomVector(rng, n), q = randomVector(rng, n);
    const Eigen::VectorXd invDiag = randomVector(rng, n).cwiseAbs().array() + 0.5;
    Eigen::VectorXd u = randomVector(rng, n), r = randomVector(rng, n);
    const double alpha = 0.37, beta = 0.61;
    const Eigen::VectorXd uExpected = u + alpha * d, rExpected = r - alpha * q;
    const CgResidualSums sums =
        k.advance(alpha, d.data(), q.data(), invDiag.data(), u.data(), r.data(), size_t(n));
    EXPECT_LT((u - uExpected).lpNorm<Eigen::Infinity>(), 1e-15);
    EXPECT_LT((r - rExpected).lpNorm<Eigen::Infinity>(), 1e-15);
    const Eigen::VectorXd z = invDiag.cwiseProduct(r);
    EXPECT_NEAR(sums.rr, r.squaredNorm(), 1e-12 * sums.rr);
    EXPECT_NEAR(sums.rz, r.dot(z), 1e-12 * sums.rz);

    Eigen::VectorXd direction = d;
    k.newDirection(beta, invDiag.data(), r.data(), direction.data(), size_t(n));
    EXPECT_LT((direction - (z + beta * d)).lpNorm<Eigen::Infinity>(), 1e-15);
  }
}

TEST(CgKernels, TheAvx2CopyGivesTheBaselinesBits) {
  const CgKernels* avx2 = avx2CgKernels();
  if (!avx2) GTEST_SKIP() << "no AVX2 copy in this build or on this CPU";
  const CgKernels& base = baselineCgKernels();
  std::mt19937_64 rng(7);
  for (Eigen::Index n : {1, 5, 8, 13, 3001}) {
    const Eigen::VectorXd a = randomVector(rng, n), b = randomVector(rng, n);
    EXPECT_EQ(avx2->dot(a.data(), b.data(), size_t(n)), base.dot(a.data(), b.data(), size_t(n)));
    const Eigen::VectorXd invDiag = b.cwiseAbs().array() + 0.5;
    Eigen::VectorXd u1 = randomVector(rng, n), r1 = randomVector(rng, n), u2 = u1, r2 = r1;
    const CgResidualSums s1 =
        base.advance(0.37, a.data(), b.data(), invDiag.data(), u1.data(), r1.data(), size_t(n));
    const CgResidualSums s2 =
        avx2->advance(0.37, a.data(), b.data(), invDiag.data(), u2.data(), r2.data(), size_t(n));
    EXPECT_EQ(s1.rr, s2.rr);
    EXPECT_EQ(s1.rz, s2.rz);
    EXPECT_EQ(u1, u2);
    EXPECT_EQ(r1, r2);
    Eigen::VectorXd d1 = a, d2 = a;
    base.newDirection(0.61, invDiag.data(), r1.data(), d1.data(), size_t(n));
    avx2->newDirection(0.61, invDiag.data(), r1.data(), d2.data(), size_t(n));
    EXPECT_EQ(d1, d2);
  }
}

}  // namespace
}  // namespace shearlab
