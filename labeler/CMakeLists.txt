# labeler: the simulated CLRVis human, the DRLHP oracle baseline and (later) the web page, as
# libraries testable without DDS.
clrvis_library(clrvis_labeler
  SOURCES
    drlhp.cc
    ward.cc
    simulated_human.cc
  DEPS clrvis_core Eigen3::Eigen)

clrvis_test(labeler_test SOURCES drlhp_test.cc ward_test.cc DEPS clrvis_labeler)
