#include "host/lti/eigenvalues.hpp"

#include <Eigen/Eigenvalues>

namespace lazo {
namespace lti {

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& a, bool* converged) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(a, false);
  if (converged) *converged = solver.info() == Eigen::Success;
  return solver.eigenvalues();
}

}  // namespace lti
}  // namespace lazo
