#pragma once
// InlineMatrix<R, C>: a fixed-capacity double matrix stored inside the object, usable as an Eigen
// expression (it is an Eigen::Map onto its own array: m(i, j), m.block(...), m.setZero(), m = X).
// Why: Eigen refuses fixed-size Eigen::Matrix objects above EIGEN_STACK_ALLOCATION_LIMIT (128 KB),
// and the QP's C (480 x 112 for the MPC) and the large test instances are bigger. The object still
// has no heap: it lives wherever its owner lives (static storage, or a unique_ptr in test code).
#include <Eigen/Core>

namespace dodge::qp {

template <int Rows, int Cols>
class InlineMatrix : public Eigen::Map<Eigen::Matrix<double, Rows, Cols>, Eigen::AlignedMax> {
  using Base = Eigen::Map<Eigen::Matrix<double, Rows, Cols>, Eigen::AlignedMax>;

 public:
  // Zero-initialised: no uninitialised memory in core.
  InlineMatrix() : Base(storage_) { Base::setZero(); }
  InlineMatrix(const InlineMatrix& other) : Base(storage_) { Base::operator=(other); }
  InlineMatrix& operator=(const InlineMatrix& other) {
    Base::operator=(other);
    return *this;
  }
  template <typename Derived>
  InlineMatrix& operator=(const Eigen::DenseBase<Derived>& other) {
    Base::operator=(other);
    return *this;
  }

 private:
  alignas(64) double storage_[Rows * Cols];
};

}  // namespace dodge::qp
