#include "support/symmetric_eigenvalues.hpp"

#include <Eigen/Eigenvalues>

namespace dodge::test {

Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues();
}

}  // namespace dodge::test
