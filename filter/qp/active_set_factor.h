// Internal to filter/qp: the factorisation that the Goldfarb-Idnani method keeps for its active set,
// H = L L', J = L^-T Q and upper-triangular R with J' N = [R; 0] for the active normals N.
#pragma once

#include <Eigen/Core>

namespace semsafe::qp::detail {

// Dense n x n matrices live in buffers sized once by reserve() and are addressed column-major with
// leading dimension n (the current problem's size), so no call after reserve() allocates.
class ActiveSetFactor {
 public:
  void reserve(int n_max);

  // Cholesky of the lower triangle of H and J = L^-T, with no active constraint. Returns false
  // when a pivot is not positive or below relative_pivot_tol times the largest diagonal of H.
  bool factorize(const Eigen::MatrixXd& H, int n, double relative_pivot_tol);

  // x = -H^-1 g, the unconstrained minimiser.
  void unconstrained_minimiser(const double* g, double* x) const;

  // d = J' v for a dense normal v, or d = sign * J' e_i for a signed unit normal.
  void project(const double* v, double* d) const;
  void project_unit(int i, double sign, double* d) const;

  // Returns ||d[q:]||^2 and sets z = J[:, q:] d[q:], the primal step direction H^-1-projected
  // off the active normals.
  double primal_direction(const double* d, double* z) const;
  // Returns ||d[q:]||^2 without forming z.
  double inactive_part_norm2(const double* d) const;

  // r = R^-1 d[:q], the change of the active multipliers per unit of the new one.
  void dual_direction(const double* d, double* r) const;

  // w = R^-T v[:q] (forward substitution with R').
  void solve_r_transposed(const double* v, double* w) const;
  // out = J[:, :q] w, the H^-1-weighted combination of the active normals.
  void active_combination(const double* w, double* out) const;

  // Appends the normal whose projection is d (d is rotated in place) as active column q.
  void append(double* d);
  // Removes active column k (0 <= k < q), restoring R to triangular form.
  void remove(int k);

  int num_active() const { return q_; }
  int size() const { return n_; }

 private:
  double* col(Eigen::VectorXd& m, int j) { return m.data() + static_cast<Eigen::Index>(j) * n_; }
  const double* col(const Eigen::VectorXd& m, int j) const {
    return m.data() + static_cast<Eigen::Index>(j) * n_;
  }

  int n_ = 0;
  int q_ = 0;
  Eigen::VectorXd L_;  // lower-triangular Cholesky factor
  Eigen::VectorXd J_;
  Eigen::VectorXd R_;
};

}  // namespace semsafe::qp::detail
