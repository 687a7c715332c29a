// Internal to filter/qp: checks a QpProblem's sizes and numbers before the solver touches it, so that
// bad input becomes kInvalidInput with a one-line reason instead of NaN or a crash.
#pragma once

#include "filter/qp/dense_qp.h"

namespace semsafe::qp::detail {

struct InputCheck {
  bool ok = true;
  const char* detail = "";  // static text naming what is wrong
  int index = -1;           // row of H/g/A, constraint (row i or m + i for box i); -1 if none
};

// Everything except positive definiteness of H, which the Cholesky factorisation decides.
InputCheck check_problem(const QpProblem& problem);

}  // namespace semsafe::qp::detail
