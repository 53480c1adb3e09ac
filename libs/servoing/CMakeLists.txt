# Image-based visual servoing of the bounding-box centre with the wrist joints 5, 6, 7.
quadsag_add_library(servoing
  SOURCES src/ibvs.cpp
  PUBLIC_DEPS quadsag::model Eigen3::Eigen)
quadsag_add_test(servoing_test SOURCES test/ibvs_test.cpp DEPS quadsag::servoing LABELS unit)
