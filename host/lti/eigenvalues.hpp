#pragma once
/// The eigenvalues of a real matrix, compiled once: Eigen's EigenSolver costs ~8 s of compile
/// time in every file that instantiates it (docs/build.md), so the files that need eigenvalues
/// call this instead of Eigen's MatrixBase::eigenvalues().
#include <Eigen/Core>

namespace lazo {
namespace lti {

/// Eigen's a.eigenvalues() (EigenSolver without eigenvectors), unordered. converged, when given,
/// is set to whether the QR iteration converged.
Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& a, bool* converged = nullptr);

}  // namespace lti
}  // namespace lazo
