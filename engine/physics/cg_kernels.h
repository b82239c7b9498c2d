// The conjugate gradient's vector work in three passes per iteration instead of eight (the
// implicit step's solves spent a third of their instructions here). Sums are taken in four
// interleaved lanes in a fixed order, so that they vectorise without reordering, and the file
// is built without contracting into fused multiply-adds: the baseline x86-64 copy and the AVX2
// one (chosen at start-up where the CPU has it) give the same bits, so a run does not depend
// on the CPU it ran on. (A -march=native build is its own: its other code contracts.)
#pragma once
#include <cstddef>

namespace shearlab {

struct CgResidualSums {
  double rr = 0;  // r.r
  double rz = 0;  // r.M^-1 r, the Jacobi preconditioner M
};

// One copy of the kernels.
struct CgKernels {
  double (*dot)(const double* a, const double* b, size_t n);
  // u += alpha d, r -= alpha q; and the new residual's sums.
  CgResidualSums (*advance)(double alpha, const double* d, const double* q, const double* invDiag,
                            double* u, double* r, size_t n);
  // d = M^-1 r + beta d.
  void (*newDirection)(double beta, const double* invDiag, const double* r, double* d, size_t n);
};
const CgKernels& baselineCgKernels();
const CgKernels* avx2CgKernels();  // null where the build or the CPU has none
const CgKernels& cgKernels();      // the AVX2 copy where there is one, else the baseline

}  // namespace shearlab
