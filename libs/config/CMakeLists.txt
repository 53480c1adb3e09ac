quadsag_add_library(config
  SOURCES src/yaml_reader.cpp
  PUBLIC_DEPS yaml-cpp Eigen3::Eigen)
quadsag_add_test(config_test SOURCES test/yaml_reader_test.cpp DEPS quadsag::config)
