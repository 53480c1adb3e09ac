# quadsag_viz: videos and PNG plots from any recorded run (tools/sag video, tools/sag plot).
# A thin main over an internal library (not installed): log reading, the plot module, the
# third-person view (through the simulator's render scene) and the video writer.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

add_library(quadsag_viz_lib STATIC
  src/run_log.cpp src/plot.cpp src/plots.cpp src/third_person.cpp src/video.cpp)
target_include_directories(quadsag_viz_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadsag_viz_lib
  PUBLIC quadsag::simnode quadsag::scenario quadsag::lcmtypes quadsag::camera_codec
         opencv_core opencv_imgproc
         opencv_imgcodecs opencv_videoio
  PRIVATE quadsag::bus quadsag_warnings)
set_target_properties(quadsag_viz_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)

quadsag_add_executable(quadsag_viz SOURCES main.cpp DEPS quadsag_viz_lib)
target_compile_definitions(quadsag_viz PRIVATE QUADSAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

quadsag_add_test(viz_test
  SOURCES test/test_log.cpp test/run_log_test.cpp test/plot_test.cpp test/plots_test.cpp
          test/video_test.cpp
  DEPS quadsag_viz_lib
  LABELS unit)
