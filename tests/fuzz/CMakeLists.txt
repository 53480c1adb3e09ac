# libFuzzer targets, one per input surface (README "Sanitizers and fuzzing"): only with
# -DQUADSAG_FUZZ=ON and clang; tools/fuzz/run.sh configures, builds and runs them.
if(NOT QUADSAG_FUZZ)
  return()
endif()

set(types_dir QUADSAG_LCMTYPES_DIR="${PROJECT_SOURCE_DIR}/lcmtypes")
add_custom_target(quadsag_fuzz)

# quadsag_add_fuzzer(<name> SOURCES ... DEPS ...): fuzz_<name>, seeds in corpus/<name>/.
function(quadsag_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} quadsag_warnings)
  target_compile_definitions(${target} PRIVATE ${types_dir})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(quadsag_fuzz ${target})
  # The committed corpus (crash inputs included) replayed once: a regression test.
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(IS_DIRECTORY ${corpus})
    add_test(NAME fuzz_corpus_${name} COMMAND ${target} -runs=0 -timeout=10 ${corpus})
    set_tests_properties(fuzz_corpus_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
endfunction()

quadsag_add_fuzzer(messages SOURCES fuzz_messages.cpp DEPS quadsag::bus)
quadsag_add_fuzzer(lcm_schema SOURCES fuzz_lcm_schema.cpp DEPS quadsag::lcmreflect)
quadsag_add_fuzzer(lcm_decode SOURCES fuzz_lcm_decode.cpp DEPS quadsag::lcmreflect)
quadsag_add_fuzzer(scenario SOURCES fuzz_scenario.cpp DEPS quadsag::scenario)
quadsag_add_fuzzer(graph SOURCES fuzz_graph.cpp DEPS quadsag::launcher)
# params.cpp alone: the grasping library itself needs PCL and Ceres, not its config reader.
quadsag_add_fuzzer(config
  SOURCES fuzz_config.cpp ${PROJECT_SOURCE_DIR}/libs/grasping/src/params.cpp
  DEPS quadsag::arm_control quadsag::locomotion quadsag::perception quadsag::model quadsag::config)
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/libs/grasping/include)
quadsag_add_fuzzer(tree_xml SOURCES fuzz_tree_xml.cpp DEPS quadsag::behavior)
# The log reader alone (quadsag_log_io): the replay engine links the controller nodes.
quadsag_add_fuzzer(log SOURCES fuzz_log.cpp DEPS quadsag_log_io quadsag::bus)

# Binary seeds (encoded sample messages, a short log) generated into the build tree.
add_executable(quadsag_fuzz_make_seeds make_seeds.cpp)
target_link_libraries(quadsag_fuzz_make_seeds PRIVATE quadsag_log_io quadsag::bus
                      quadsag::lcmreflect quadsag_warnings)
target_compile_definitions(quadsag_fuzz_make_seeds PRIVATE ${types_dir})
add_dependencies(quadsag_fuzz quadsag_fuzz_make_seeds)
