#pragma once
// Optimal assignment (Kuhn-Munkres, O(n^2 m) with potentials and shortest augmenting
// paths) for a rectangular cost matrix.

#include <Eigen/Core>
#include <vector>

namespace memnav {

/// Rows assigned to distinct columns at least total cost; every row is assigned when
/// rows <= cols, every column otherwise. Entries >= `forbidden` are never chosen: their
/// rows (or columns) stay unassigned instead. Returns, per row, its column or -1.
std::vector<int> optimal_assignment(const Eigen::MatrixXd& cost, double forbidden);

}  // namespace memnav
