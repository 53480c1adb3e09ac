# Arm controller in the real simulator, in-process (label sim): the thesis' decoupled servoing
# and search experiments. Plots (PNG) go to ${PROJECT_BINARY_DIR}/tests/arm_control/plots.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
quadsag_add_test(arm_control_sim_test SOURCES arm_control_sim_test.cpp
  DEPS quadsag::arm_control quadsag::locomotion quadsag::sim opencv_core opencv_imgproc opencv_imgcodecs
  LABELS sim TIMEOUT 900)
