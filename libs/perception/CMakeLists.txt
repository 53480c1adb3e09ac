# Perception: colour (HSV) and YOLO (OpenCV dnn, ONNX) detectors, target tracking, depth to 3D.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc dnn)

quadsag_add_library(perception
  SOURCES src/config.cpp src/color_detector.cpp src/yolo_detector.cpp src/tracker.cpp
          src/depth.cpp src/pipeline.cpp
  PUBLIC_DEPS quadsag::config Eigen3::Eigen opencv_core opencv_imgproc opencv_dnn)

quadsag_add_test(perception_test
  SOURCES test/color_detector_test.cpp test/tracker_test.cpp test/depth_test.cpp
          test/yolo_decode_test.cpp test/yolo_model_test.cpp test/config_test.cpp
  DEPS quadsag::perception
  LABELS unit)

quadsag_add_benchmark(perception_benchmark SOURCES benchmark/color_detector_benchmark.cpp
  DEPS quadsag::perception)
