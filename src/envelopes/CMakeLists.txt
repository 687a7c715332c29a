# src/envelopes/: point sets of objects + semantic context -> superquadric envelopes for the filter.
semsafe_library(semsafe_envelopes
  SOURCES point_ops.cpp bounding_fitter.cpp tightest_fitter.cpp spatial_relations.cpp build_envelopes.cpp
  DEPS semsafe_geometry semsafe_context Eigen3::Eigen)
