#pragma once
// Eigenvalues of a symmetric matrix, for tests that check covariances are positive (semi-)definite.
// Compiled once here: Eigen's SelfAdjointEigenSolver costs ~15 s of compile time for every
// matrix size a test file instantiates it for (three builds over in scripts/test).
#include <Eigen/Core>

namespace dodge::test {

// The eigenvalues of the symmetric matrix m (its lower triangle is read), in ascending order.
Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& m);

inline double min_symmetric_eigenvalue(const Eigen::MatrixXd& m) {
  return symmetric_eigenvalues(m).minCoeff();
}
inline double max_symmetric_eigenvalue(const Eigen::MatrixXd& m) {
  return symmetric_eigenvalues(m).maxCoeff();
}

}  // namespace dodge::test
