# tests/envelopes/: bounding fitter, the twelve spatial relations and build_envelopes.
if(TARGET semsafe_envelopes)
  semsafe_gtest(test_envelopes
    SOURCES test_bounding_fitter.cpp test_tightest_fitter.cpp test_spatial_relations.cpp test_build_envelopes.cpp
    DEPS semsafe_envelopes)
endif()
