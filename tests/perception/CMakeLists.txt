# The detector on frames rendered by the real simulator's wrist camera.
quadsag_add_test(detector_sim_test SOURCES detector_sim_test.cpp
                 DEPS quadsag::simnode quadsag::perception quadsag::camera_codec LABELS sim
                 TIMEOUT 300)
