# The whole SAG mission with the real supervisor, all nodes in one process on memq
# (tests/harness): deterministic and faster than the process graph; `tools/sag run` and the e2e
# test run the same mission with the real executables.
quadsag_add_test(sag_graph_test SOURCES sag_graph_test.cpp DEPS quadsag_graph_harness quadsag_run_support
                 LABELS sim TIMEOUT 900)
target_compile_definitions(sag_graph_test PRIVATE QUADSAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
