# lcmreflect: LCM type definitions (.lcm) parsed at run time, lcm-gen fingerprints, and a decoder
# from raw message bytes to named fields. No LCM library needed: the log tools use it to read any
# channel without generated code.
quadsag_add_library(lcmreflect
  SOURCES src/parser.cpp src/type_registry.cpp src/decoder.cpp src/wire_check.cpp)

if(BUILD_TESTING)
  # Extra types with every feature of the language, compiled by lcm-gen for the reference hashes.
  file(GLOB test_lcm_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/lcm/*.lcm)
  list(SORT test_lcm_files)
  set(test_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/test_gen)
  set(test_headers)
  foreach(f ${test_lcm_files})
    get_filename_component(stem ${f} NAME_WE)
    list(APPEND test_headers ${test_gen_dir}/lcmreflect_test/${stem}.hpp)
  endforeach()
  add_custom_command(
    OUTPUT ${test_headers}
    COMMAND ${LCM_GEN} --cpp --cpp-std=c++11 --cpp-hpath ${test_gen_dir} ${test_lcm_files}
    DEPENDS ${test_lcm_files}
    COMMENT "lcm-gen: lcmreflect test types")
  add_custom_target(quadsag_lcmreflect_test_gen DEPENDS ${test_headers})

  quadsag_add_test(lcmreflect_test
    SOURCES test/parser_test.cpp test/fingerprint_test.cpp test/decoder_test.cpp
            test/tricky_types_test.cpp test/wire_check_test.cpp
    DEPS quadsag::lcmreflect quadsag::lcmtypes)
  add_dependencies(lcmreflect_test quadsag_lcmreflect_test_gen)
  target_include_directories(lcmreflect_test SYSTEM PRIVATE ${test_gen_dir})
  target_compile_definitions(lcmreflect_test PRIVATE
    LCMREFLECT_TEST_LCM_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/lcm")
endif()
