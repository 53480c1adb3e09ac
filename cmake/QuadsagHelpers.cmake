# Small helpers so every library, test and benchmark is declared the same way.

# Warnings for our own code only (never leaks to consumers of the installed package).
add_library(quadsag_warnings INTERFACE)
target_compile_options(quadsag_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wno-unused-parameter
                       $<$<BOOL:${QUADSAG_WERROR}>:-Werror>)

# Sanitizers apply to every target (our libraries, tests and processes alike).
set(quadsag_sanitizers "")
if(QUADSAG_SANITIZE MATCHES "^(ON|On|on|TRUE|True|true|YES|yes|1)$")
  set(quadsag_sanitizers "address,undefined")
elseif(QUADSAG_SANITIZE)
  set(quadsag_sanitizers "${QUADSAG_SANITIZE}")
endif()
if(QUADSAG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "QUADSAG_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14 "
                        "-DCMAKE_C_COMPILER=clang-14; the compiler is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(NOT quadsag_sanitizers)
    set(quadsag_sanitizers "address,undefined")
  endif()
  # Coverage feedback from the code under test; the fuzz executables add -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(quadsag_sanitizers)
  if(quadsag_sanitizers MATCHES "thread" AND quadsag_sanitizers MATCHES "address")
    message(FATAL_ERROR "QUADSAG_SANITIZE: thread and address cannot be combined")
  endif()
  add_compile_options(-fsanitize=${quadsag_sanitizers} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${quadsag_sanitizers})
  if(quadsag_sanitizers MATCHES "undefined")
    # A UB report fails the test instead of scrolling by.
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  message(STATUS "quadsag: sanitizers ${quadsag_sanitizers}")
endif()

# Several people add folders in parallel: a test whose sources are not written yet is skipped
# with a warning in a developer build, and is an error where warnings are (CI).
function(quadsag_sources_exist out)
  set(ok TRUE)
  foreach(src ${ARGN})
    if(NOT IS_ABSOLUTE ${src})
      set(src ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    endif()
    if(NOT EXISTS ${src})
      set(ok FALSE)
      set(missing ${src})
    endif()
  endforeach()
  if(NOT ok)
    if(QUADSAG_WERROR)
      message(FATAL_ERROR "quadsag: missing source ${missing}")
    endif()
    message(WARNING "quadsag: missing source ${missing}; target skipped")
  endif()
  set(${out} ${ok} PARENT_SCOPE)
endfunction()

# quadsag_add_library(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates target quadsag_<name>, alias quadsag::<name>, public headers in include/.
function(quadsag_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target quadsag_${name})
  if(ARG_SOURCES)
    add_library(${target} ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS}
                          $<BUILD_INTERFACE:quadsag_warnings>)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC_DEPS})
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  add_library(quadsag::${name} ALIAS ${target})
  install(TARGETS ${target} EXPORT quadsagTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# quadsag_add_test(<name> SOURCES ... [DEPS ...] [LABELS ...] [TIMEOUT s])
# A GoogleTest executable registered with CTest, one CTest case per TEST().
function(quadsag_add_test name)
  if(NOT BUILD_TESTING)
    return()
  endif()
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  quadsag_sources_exist(ok ${ARG_SOURCES})
  if(NOT ok)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  # quadsag::testing counts heap allocations (see quadsag/testing/allocation_counter.hpp).
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} quadsag::testing GTest::gtest GTest::gtest_main
                        quadsag_warnings)
  target_compile_definitions(${name} PRIVATE
    QUADSAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" QUADSAG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # An empty LABELS value would be dropped and shift TIMEOUT into its place.
  set(props TIMEOUT ${ARG_TIMEOUT})
  if(ARG_LABELS)
    list(APPEND props LABELS "${ARG_LABELS}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES ${props})
endfunction()

# quadsag_add_benchmark(<name> SOURCES ... [DEPS ...]) -- only with QUADSAG_BENCHMARKS=ON.
# Built by the `benchmarks` target only (not by `all`, so turning them on costs the test build
# nothing), into <build>/bench/, where tools/bench/bench.sh runs every program it finds.
function(quadsag_add_benchmark name)
  if(NOT QUADSAG_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  quadsag_sources_exist(ok ${ARG_SOURCES})
  if(NOT ok)
    return()
  endif()
  add_executable(${name} EXCLUDE_FROM_ALL ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark quadsag_warnings)
  target_compile_definitions(${name} PRIVATE QUADSAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  add_dependencies(benchmarks ${name})
endfunction()
if(QUADSAG_BENCHMARKS)
  add_custom_target(benchmarks)
endif()

# quadsag_add_executable(<name> SOURCES ... [DEPS ...]): a process or tool, installed to bin/.
function(quadsag_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} quadsag_warnings)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
