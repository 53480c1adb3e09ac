# Arm controller in the real simulator, in-process (label sim): the thesis' decoupled servoing,
# search, alignment and approach experiments, the legs driven by the real trunk controller
# (libs/locomotion) on the arm controller's BASE_COMMAND. About 25 s of wall time unloaded in all
# (~130 s of sim time). Plots (PNG) go to ${PROJECT_BINARY_DIR}/tests/arm_control/plots.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
quadsag_add_test(arm_control_sim_test SOURCES arm_control_sim_test.cpp
  DEPS quadsag::arm_control quadsag::locomotion quadsag::sim opencv_core opencv_imgproc
       opencv_imgcodecs
  LABELS sim TIMEOUT 300)
# The near search posture in rendered scenes through the real colour detector (issue 16 item 6).
quadsag_add_test(near_search_sim_test SOURCES near_search_sim_test.cpp
  DEPS quadsag::arm_control quadsag::simnode quadsag::perception opencv_core opencv_imgproc
       opencv_imgcodecs
  LABELS sim TIMEOUT 300)
