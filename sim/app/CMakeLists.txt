quadsag_add_library(simnode
  SOURCES src/sim_node.cpp src/world_scene.cpp
  PUBLIC_DEPS quadsag::sim quadsag::bus quadsag::render quadsag::scenario quadsag::config
  PRIVATE_DEPS quadsag::camera_codec)
quadsag_add_executable(quadsag_simulator SOURCES main.cpp DEPS quadsag::simnode)
target_compile_definitions(quadsag_simulator PRIVATE QUADSAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
quadsag_add_test(sim_node_test SOURCES test/sim_node_test.cpp DEPS quadsag::simnode
                 LABELS sim TIMEOUT 300)
quadsag_add_benchmark(sim_node_benchmark SOURCES benchmark/sim_node_benchmark.cpp
                      DEPS quadsag::simnode)
