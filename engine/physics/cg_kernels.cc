#include "engine/physics/cg_kernels.h"

#include <cstring>

// Vec4's helpers are inlined: no vector crosses a call, so GCC's ABI note does not apply.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace shearlab {
namespace {

// Four doubles in one register where the CPU has them (AVX2), two where it has SSE2 only: the
// same operations in the same order either way.
typedef double Vec4 __attribute__((vector_size(32)));

Vec4 load(const double* p) {
  Vec4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
void store(double* p, Vec4 v) {
  std::memcpy(p, &v, sizeof v);
}
double total(Vec4 s) {
  return (s[0] + s[1]) + (s[2] + s[3]);
}

}  // namespace

// An AVX2 copy beside the baseline one, chosen at load time. No FMA: a fused multiply-add
// rounds differently, and a run must not depend on the CPU it ran on.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define SHEARLAB_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SHEARLAB_VECTOR_CLONES
#endif

SHEARLAB_VECTOR_CLONES
double dotProduct(const double* a, const double* b, size_t n) {
  Vec4 s = {0, 0, 0, 0};
  size_t i = 0;
  for (; i + 4 <= n; i += 4) s += load(a + i) * load(b + i);
  for (int k = 0; i < n; ++i, ++k) s[k] += a[i] * b[i];
  return total(s);
}

SHEARLAB_VECTOR_CLONES
CgResidualSums cgAdvance(double alpha, const double* d, const double* q, const double* invDiag,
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

SHEARLAB_VECTOR_CLONES
void cgNewDirection(double beta, const double* invDiag, const double* r, double* d, size_t n) {
  size_t i = 0;
  for (; i + 4 <= n; i += 4) store(d + i, load(invDiag + i) * load(r + i) + beta * load(d + i));
  for (; i < n; ++i) d[i] = invDiag[i] * r[i] + beta * d[i];
}

}  // namespace shearlab
