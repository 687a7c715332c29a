# filter/qp: dense Goldfarb-Idnani QP solver used by the CBF-QP safety filter.
semsafe_library(semsafe_qp
  SOURCES
    dense_qp.cpp
    goldfarb_idnani.cpp
    active_set_factor.cpp
    qp_input_check.cpp
  DEPS Eigen3::Eigen)
