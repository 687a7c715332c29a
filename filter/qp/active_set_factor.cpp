#include "filter/qp/active_set_factor.h"

#include <cmath>

namespace semsafe::qp::detail {
namespace {

// Givens rotation (c, s) with c*a + s*b = h = hypot(a, b) and -s*a + c*b = 0.
struct Givens {
  double c = 1.0;
  double s = 0.0;
  double h = 0.0;
};

Givens make_givens(double a, double b) {
  Givens g;
  if (b == 0.0) {
    g.h = a;
    return g;
  }
  g.h = std::sqrt(a * a + b * b);
  // The plain formula only fails for entries beyond ~1e154 or below ~1e-154.
  if (!(g.h > 1e-150 && g.h < 1e150)) g.h = std::hypot(a, b);
  g.c = a / g.h;
  g.s = b / g.h;
  return g;
}

// Rotates columns u and v (length n) by (c, s): u <- c u + s v, v <- -s u + c v.
void rotate_columns(double* u, double* v, int n, const Givens& g) {
  for (int i = 0; i < n; ++i) {
    const double ui = u[i];
    const double vi = v[i];
    u[i] = g.c * ui + g.s * vi;
    v[i] = -g.s * ui + g.c * vi;
  }
}

}  // namespace

void ActiveSetFactor::reserve(int n_max) {
  const Eigen::Index size = static_cast<Eigen::Index>(n_max) * n_max;
  if (L_.size() < size) {
    L_.setZero(size);
    J_.setZero(size);
    R_.setZero(size);
  }
}

bool ActiveSetFactor::factorize(const Eigen::MatrixXd& H, int n, double relative_pivot_tol) {
  n_ = n;
  q_ = 0;
  double max_diagonal = 0.0;
  for (int j = 0; j < n; ++j) max_diagonal = H(j, j) > max_diagonal ? H(j, j) : max_diagonal;
  const double min_pivot = relative_pivot_tol * max_diagonal;

  // Column-by-column Cholesky of the lower triangle.
  for (int j = 0; j < n; ++j) {
    double* Lj = col(L_, j);
    double pivot = H(j, j);
    for (int k = 0; k < j; ++k) pivot -= L_[j + k * n] * L_[j + k * n];
    if (!(pivot > min_pivot) || !(pivot > 0.0)) return false;
    const double ljj = std::sqrt(pivot);
    for (int i = 0; i < j; ++i) Lj[i] = 0.0;
    Lj[j] = ljj;
    for (int i = j + 1; i < n; ++i) {
      double v = H(i, j);
      for (int k = 0; k < j; ++k) v -= L_[i + k * n] * L_[j + k * n];
      Lj[i] = v / ljj;
    }
  }

  // J = L^-T is upper triangular: solve L' J_j = e_j by back substitution.
  for (int j = 0; j < n; ++j) {
    double* Jj = col(J_, j);
    for (int i = j + 1; i < n; ++i) Jj[i] = 0.0;
    Jj[j] = 1.0 / L_[j + j * n];
    for (int i = j - 1; i >= 0; --i) {
      const double* Li = col(L_, i);
      double v = 0.0;
      for (int k = i + 1; k <= j; ++k) v += Li[k] * Jj[k];
      Jj[i] = -v / Li[i];
    }
  }
  return true;
}

void ActiveSetFactor::unconstrained_minimiser(const double* g, double* x) const {
  // Only valid right after factorize (q = 0, J = L^-T): x = -J J' g.
  for (int i = 0; i < n_; ++i) x[i] = 0.0;
  for (int k = 0; k < n_; ++k) {
    const double* Jk = col(J_, k);
    double dk = 0.0;
    for (int i = 0; i <= k; ++i) dk += Jk[i] * g[i];
    for (int i = 0; i <= k; ++i) x[i] -= Jk[i] * dk;
  }
}

void ActiveSetFactor::project(const double* v, double* d) const {
  for (int k = 0; k < n_; ++k) {
    const double* Jk = col(J_, k);
    double dk = 0.0;
    for (int i = 0; i < n_; ++i) dk += Jk[i] * v[i];
    d[k] = dk;
  }
}

void ActiveSetFactor::project_unit(int i, double sign, double* d) const {
  for (int k = 0; k < n_; ++k) d[k] = sign * J_[i + static_cast<Eigen::Index>(k) * n_];
}

double ActiveSetFactor::primal_direction(const double* d, double* z) const {
  for (int i = 0; i < n_; ++i) z[i] = 0.0;
  double norm2 = 0.0;
  for (int k = q_; k < n_; ++k) {
    const double* Jk = col(J_, k);
    const double dk = d[k];
    norm2 += dk * dk;
    for (int i = 0; i < n_; ++i) z[i] += Jk[i] * dk;
  }
  return norm2;
}

double ActiveSetFactor::inactive_part_norm2(const double* d) const {
  double norm2 = 0.0;
  for (int k = q_; k < n_; ++k) norm2 += d[k] * d[k];
  return norm2;
}

void ActiveSetFactor::dual_direction(const double* d, double* r) const {
  // Column-oriented back substitution keeps the inner loop on contiguous memory.
  for (int i = 0; i < q_; ++i) r[i] = d[i];
  for (int k = q_ - 1; k >= 0; --k) {
    const double* Rk = col(R_, k);
    r[k] /= Rk[k];
    const double rk = r[k];
    for (int i = 0; i < k; ++i) r[i] -= Rk[i] * rk;
  }
}

void ActiveSetFactor::solve_r_transposed(const double* v, double* w) const {
  for (int i = 0; i < q_; ++i) {
    const double* Ri = col(R_, i);
    double s = v[i];
    for (int k = 0; k < i; ++k) s -= Ri[k] * w[k];
    w[i] = s / Ri[i];
  }
}

void ActiveSetFactor::active_combination(const double* w, double* out) const {
  for (int i = 0; i < n_; ++i) out[i] = 0.0;
  for (int k = 0; k < q_; ++k) {
    const double* Jk = col(J_, k);
    const double wk = w[k];
    for (int i = 0; i < n_; ++i) out[i] += Jk[i] * wk;
  }
}

void ActiveSetFactor::append(double* d) {
  // Rotate d[q:] onto d[q] from the bottom up; the same rotations on J keep J' n = d.
  for (int k = n_ - 1; k > q_; --k) {
    const Givens g = make_givens(d[k - 1], d[k]);
    if (g.s == 0.0) continue;
    d[k - 1] = g.h;
    d[k] = 0.0;
    rotate_columns(col(J_, k - 1), col(J_, k), n_, g);
  }
  double* Rq = col(R_, q_);
  for (int i = 0; i <= q_; ++i) Rq[i] = d[i];
  for (int i = q_ + 1; i < n_; ++i) Rq[i] = 0.0;
  ++q_;
}

void ActiveSetFactor::remove(int k) {
  // Shift columns k+1.. left; R becomes upper Hessenberg from column k, which row rotations
  // (mirrored on the columns of J) return to triangular form.
  for (int j = k; j < q_ - 1; ++j) {
    const double* src = col(R_, j + 1);
    double* dst = col(R_, j);
    for (int i = 0; i <= j + 1; ++i) dst[i] = src[i];
  }
  for (int j = k; j < q_ - 1; ++j) {
    const Givens g = make_givens(R_[j + static_cast<Eigen::Index>(j) * n_],
                                 R_[j + 1 + static_cast<Eigen::Index>(j) * n_]);
    if (g.s == 0.0) continue;
    for (int c = j; c < q_ - 1; ++c) {
      double* Rc = col(R_, c);
      const double a = Rc[j];
      const double b = Rc[j + 1];
      Rc[j] = g.c * a + g.s * b;
      Rc[j + 1] = -g.s * a + g.c * b;
    }
    R_[j + 1 + static_cast<Eigen::Index>(j) * n_] = 0.0;
    rotate_columns(col(J_, j), col(J_, j + 1), n_, g);
  }
  --q_;
}

}  // namespace semsafe::qp::detail
