# Locomotion in the real simulator: the trunk controller closing the loop on sim::World.
add_library(quadsag_locomotion_sim_harness STATIC sim_harness.cpp)
target_include_directories(quadsag_locomotion_sim_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadsag_locomotion_sim_harness PUBLIC quadsag::locomotion quadsag::sim
                      PRIVATE quadsag_warnings)
target_compile_definitions(quadsag_locomotion_sim_harness PRIVATE
  QUADSAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

quadsag_add_test(locomotion_sim_test SOURCES locomotion_sim_test.cpp
  DEPS quadsag_locomotion_sim_harness LABELS sim TIMEOUT 600)
