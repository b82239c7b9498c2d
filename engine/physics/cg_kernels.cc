#include "engine/physics/cg_kernels.h"

#include <cstring>

namespace shearlab {
namespace {

// Four doubles: one register with AVX2, two with SSE2 only; the same operations in the same
// order either way.
typedef double Vec4 __attribute__((vector_size(32)));

[[gnu::always_inline]] inline Vec4 load(const double* p) {
  Vec4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(double* p, Vec4 v) {
  std::memcpy(p, &v, sizeof v);
}
[[gnu::always_inline]] inline double total(Vec4 s) {
  return (s[0] + s[1]) + (s[2] + s[3]);
}

[[gnu::always_inline]] inline double dotBody(const double* a, const double* b, size_t n) {
  Vec4 s = {0, 0, 0, 0};
  size_t i = 0;
  for (; i + 4 <= n; i += 4) s += load(a + i) * load(b + i);
  for (int k = 0; i < n; ++i, ++k) s[k] += a[i] * b[i];
  return total(s);
}

[[gnu::always_inline]] inline CgResidualSums advanceBody(double alpha, const double* d,
                                                         const double* q, const double* invDiag,
                                                         double* u, double* r, size_t n) {
  Vec4 rr = {0, 0, 0, 0}, rz = {0, 0, 0, 0};
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    store(u + i, load(u + i) + alpha * load(d + i));
    const Vec4 ri = load(r + i) - alpha * load(q + i);
    store(r + i, ri);
    rr += ri * ri;
    rz += ri * (load(invDiag + i) * ri);
  }
  for (int k = 0; i < n; ++i, ++k) {
    u[i] += alpha * d[i];
    const double ri = r[i] - alpha * q[i];
    r[i] = ri;
    rr[k] += ri * ri;
    rz[k] += ri * (invDiag[i] * ri);
  }
  return {total(rr), total(rz)};
}

[[gnu::always_inline]] inline void directionBody(double beta, const double* invDiag,
                                                 const double* r, double* d, size_t n) {
  size_t i = 0;
  for (; i + 4 <= n; i += 4) store(d + i, load(invDiag + i) * load(r + i) + beta * load(d + i));
  for (; i < n; ++i) d[i] = invDiag[i] * r[i] + beta * d[i];
}

double dotBaseline(const double* a, const double* b, size_t n) {
  return dotBody(a, b, n);
}
CgResidualSums advanceBaseline(double alpha, const double* d, const double* q,
                               const double* invDiag, double* u, double* r, size_t n) {
  return advanceBody(alpha, d, q, invDiag, u, r, n);
}
void directionBaseline(double beta, const double* invDiag, const double* r, double* d, size_t n) {
  directionBody(beta, invDiag, r, d, n);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SHEARLAB_AVX2_KERNELS 1
// AVX2 without FMA (target "avx2" does not enable it).
[[gnu::target("avx2")]] double dotAvx2(const double* a, const double* b, size_t n) {
  return dotBody(a, b, n);
}
[[gnu::target("avx2")]] CgResidualSums advanceAvx2(double alpha, const double* d, const double* q,
                                                   const double* invDiag, double* u, double* r,
                                                   size_t n) {
  return advanceBody(alpha, d, q, invDiag, u, r, n);
}
[[gnu::target("avx2")]] void directionAvx2(double beta, const double* invDiag, const double* r,
                                           double* d, size_t n) {
  directionBody(beta, invDiag, r, d, n);
}
#endif

}  // namespace

const CgKernels& baselineCgKernels() {
  static const CgKernels kernels{dotBaseline, advanceBaseline, directionBaseline};
  return kernels;
}

const CgKernels* avx2CgKernels() {
#ifdef SHEARLAB_AVX2_KERNELS
  static const CgKernels kernels{dotAvx2, advanceAvx2, directionAvx2};
  static const bool supported = __builtin_cpu_supports("avx2");
  return supported ? &kernels : nullptr;
#else
  return nullptr;
#endif
}

const CgKernels& cgKernels() {
  static const CgKernels& chosen = avx2CgKernels() ? *avx2CgKernels() : baselineCgKernels();
  return chosen;
}

}  // namespace shearlab
