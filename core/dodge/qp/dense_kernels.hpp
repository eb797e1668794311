#pragma once
// Small dense kernels of the QP solver on column-major storage (raw pointers, leading dimension
// ld). Why not Eigen's products: at n ≈ 100 its general kernels spend more instructions on
// dispatch, packing and peeling than on arithmetic; these are plain loops over contiguous
// columns that the compiler vectorises with the baseline instruction set (SSE2 / NEON), four
// columns at a time so that y is loaded and stored once per four multiply-adds.
//
// Every result is a fixed sequence of IEEE operations (no reassociation, no FMA under
// -ffp-contract=off): bit-identical for identical input on every platform.

#include <cmath>

namespace dodge::qp::kernels {

// y[0..rows) += sign · A[0..rows, 0..cols) x, A column-major with leading dimension ld; eight
// columns per pass (then four, then one), so y is loaded and stored once per eight products.
template <int Sign>
inline void accumulate_matvec(double* __restrict y, const double* __restrict a, int ld, int rows,
                              const double* __restrict x, int cols) {
  static_assert(Sign == 1 || Sign == -1, "sign is +1 or -1");
  const long s = ld;
  int c = 0;
  for (; c + 8 <= cols; c += 8) {
    const double* a0 = a + c * s;
    const double x0 = x[c], x1 = x[c + 1], x2 = x[c + 2], x3 = x[c + 3];
    const double x4 = x[c + 4], x5 = x[c + 5], x6 = x[c + 6], x7 = x[c + 7];
    for (int r = 0; r < rows; ++r) {
      const double t = ((a0[r] * x0 + a0[r + s] * x1) + (a0[r + 2 * s] * x2 + a0[r + 3 * s] * x3)) +
                       ((a0[r + 4 * s] * x4 + a0[r + 5 * s] * x5) +
                        (a0[r + 6 * s] * x6 + a0[r + 7 * s] * x7));
      if (Sign > 0) y[r] += t;
      else y[r] -= t;
    }
  }
  for (; c + 4 <= cols; c += 4) {
    const double* a0 = a + c * s;
    const double x0 = x[c], x1 = x[c + 1], x2 = x[c + 2], x3 = x[c + 3];
    for (int r = 0; r < rows; ++r) {
      const double t = (a0[r] * x0 + a0[r + s] * x1) + (a0[r + 2 * s] * x2 + a0[r + 3 * s] * x3);
      if (Sign > 0) y[r] += t;
      else y[r] -= t;
    }
  }
  for (; c < cols; ++c) {
    const double* a0 = a + c * s;
    const double x0 = x[c];
    for (int r = 0; r < rows; ++r) {
      if (Sign > 0) y[r] += a0[r] * x0;
      else y[r] -= a0[r] * x0;
    }
  }
}

// y[0..rows) -= A[0..rows, 0..cols) x.
inline void subtract_matvec(double* __restrict y, const double* __restrict a, int ld, int rows,
                            const double* __restrict x, int cols) {
  accumulate_matvec<-1>(y, a, ld, rows, x, cols);
}

// y[0..rows) += A[0..rows, 0..cols) x.
inline void add_matvec(double* __restrict y, const double* __restrict a, int ld, int rows,
                       const double* __restrict x, int cols) {
  accumulate_matvec<1>(y, a, ld, rows, x, cols);
}

// A[0..rows, c] -= w v[c] for c < cols (a rank-one update), two columns at a time.
inline void subtract_outer(double* __restrict a, int ld, int rows, const double* __restrict w,
                           const double* __restrict v, int cols) {
  int c = 0;
  for (; c + 2 <= cols; c += 2) {
    double* a0 = a + static_cast<long>(c) * ld;
    double* a1 = a0 + ld;
    const double v0 = v[c], v1 = v[c + 1];
    for (int r = 0; r < rows; ++r) {
      a0[r] -= w[r] * v0;
      a1[r] -= w[r] * v1;
    }
  }
  for (; c < cols; ++c) {
    double* a0 = a + static_cast<long>(c) * ld;
    const double v0 = v[c];
    for (int r = 0; r < rows; ++r) a0[r] -= w[r] * v0;
  }
}

// y[0..cols) = A[0..rows, 0..cols)ᵀ x: one dot product per column, two partial sums each.
inline void transposed_matvec(double* __restrict y, const double* __restrict a, int ld, int rows,
                              const double* __restrict x, int cols) {
  for (int c = 0; c < cols; ++c) {
    const double* a0 = a + static_cast<long>(c) * ld;
    double s0 = 0.0, s1 = 0.0;
    int r = 0;
    for (; r + 2 <= rows; r += 2) {
      s0 += a0[r] * x[r];
      s1 += a0[r + 1] * x[r + 1];
    }
    if (r < rows) s0 += a0[r] * x[r];
    y[c] = s0 + s1;
  }
}

// In-place Cholesky A = L Lᵀ of the lower triangle of the n x n matrix at a (left-looking: column
// j is updated by all columns to its left in one subtract_matvec, then scaled). row is scratch of
// n doubles. Returns the first pivot index j whose pivot is not > pivot_floor · floor_scale[j] and
// > 0 (not numerically positive definite), or -1.
inline int cholesky_lower(double* a, int ld, int n, const double* floor_scale, double pivot_floor,
                          double* row) {
  for (int j = 0; j < n; ++j) {
    double* lj = a + static_cast<long>(j) * ld;
    for (int k = 0; k < j; ++k) row[k] = a[j + static_cast<long>(k) * ld];
    subtract_matvec(lj + j, a + j, ld, n - j, row, j);
    const double pivot = lj[j];
    if (!(pivot > pivot_floor * floor_scale[j]) || !(pivot > 0.0)) return j;
    const double ljj = std::sqrt(pivot);
    lj[j] = ljj;
    for (int r = j + 1; r < n; ++r) lj[r] /= ljj;
  }
  return -1;
}

// Column b of L⁻¹ (rows b..n-1) into w[b..n), by forward substitution in column (axpy) form,
// four columns of L at a time (the 4 x 4 diagonal block, then the rows below it in one pass);
// w[0..b) is left untouched.
inline void lower_inverse_column(const double* l, int ld, int n, int b, double* w) {
  for (int r = b; r < n; ++r) w[r] = 0.0;
  w[b] = 1.0;
  int k = b;
  for (; k + 4 <= n; k += 4) {
    const double* l0 = l + static_cast<long>(k) * ld;
    const double* l1 = l0 + ld;
    const double* l2 = l1 + ld;
    const double* l3 = l2 + ld;
    w[k] /= l0[k];
    w[k + 1] = (w[k + 1] - l0[k + 1] * w[k]) / l1[k + 1];
    w[k + 2] = ((w[k + 2] - l0[k + 2] * w[k]) - l1[k + 2] * w[k + 1]) / l2[k + 2];
    w[k + 3] = (((w[k + 3] - l0[k + 3] * w[k]) - l1[k + 3] * w[k + 1]) - l2[k + 3] * w[k + 2]) /
               l3[k + 3];
    const double w0 = w[k], w1 = w[k + 1], w2 = w[k + 2], w3 = w[k + 3];
    for (int r = k + 4; r < n; ++r)
      w[r] -= ((l0[r] * w0 + l1[r] * w1) + (l2[r] * w2 + l3[r] * w3));
  }
  for (; k < n; ++k) {
    const double* l0 = l + static_cast<long>(k) * ld;
    w[k] /= l0[k];
    const double w0 = w[k];
    for (int r = k + 1; r < n; ++r) w[r] -= l0[r] * w0;
  }
}

}  // namespace dodge::qp::kernels
