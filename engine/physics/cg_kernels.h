// The conjugate gradient's vector work in three passes per iteration instead of eight (the
// implicit step's solves spend a third of their instructions here). Sums are taken in four
// interleaved partial sums in a fixed order, so that they vectorise without reordering: every
// build and CPU gets the same bits.
#pragma once
#include <cstddef>

namespace shearlab {

double dotProduct(const double* a, const double* b, size_t n);

struct CgResidualSums {
  double rr = 0;  // r.r
  double rz = 0;  // r.M^-1 r, the Jacobi preconditioner M
};
// u += alpha d, r -= alpha q; and the new residual's sums.
CgResidualSums cgAdvance(double alpha, const double* d, const double* q, const double* invDiag,
                         double* u, double* r, size_t n);
// d = M^-1 r + beta d.
void cgNewDirection(double beta, const double* invDiag, const double* r, double* d, size_t n);

}  // namespace shearlab
