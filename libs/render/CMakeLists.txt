quadsag_add_library(render
  SOURCES src/scene.cpp src/camera.cpp src/renderer.cpp
  PUBLIC_DEPS Eigen3::Eigen)

quadsag_add_test(render_test
  SOURCES test/scene_test.cpp test/camera_test.cpp test/renderer_test.cpp
  DEPS quadsag::render)
quadsag_add_test(render_allocation_test SOURCES test/allocation_test.cpp DEPS quadsag::render)

quadsag_add_benchmark(render_benchmark SOURCES benchmark/render_benchmark.cpp DEPS quadsag::render)
