cmake_minimum_required(VERSION 3.22)
# C is enabled because PCL's CMake config pulls VTK, which needs it.
project(quadsag VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(CTest)  # provides BUILD_TESTING (ON by default)
# OFF, ON (= address,undefined), or a list for -fsanitize=, e.g. "thread" (a build folder of its own).
set(QUADSAG_SANITIZE OFF CACHE STRING "Sanitizers: OFF, ON (address,undefined), or e.g. thread")
option(QUADSAG_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
option(QUADSAG_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(QUADSAG_BENCHMARKS "Build the Google Benchmark targets" OFF)
# Debug information: full (-g, for gdb) or lines (-g1: files and lines in stack traces and
# sanitizer reports; a third less compile time and memory, measured on arm_model.cpp: 29 s to
# 19 s). CI and the sanitizer and fuzz builds use lines.
set(QUADSAG_DEBUG_INFO full CACHE STRING "Debug information: full (-g) or lines (-g1)")
set_property(CACHE QUADSAG_DEBUG_INFO PROPERTY STRINGS full lines)
if(QUADSAG_DEBUG_INFO STREQUAL "lines")
  add_compile_options(-g1)  # after CMAKE_CXX_FLAGS_<CONFIG>'s -g on the command line: it wins
elseif(NOT QUADSAG_DEBUG_INFO STREQUAL "full")
  message(FATAL_ERROR "QUADSAG_DEBUG_INFO: '${QUADSAG_DEBUG_INFO}' is neither full nor lines")
endif()

# Every program in one folder, so tools/sag and the launcher find them by name.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
include(GNUInstallDirs)
# Installed binaries find the installed libraries.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
include(QuadsagHelpers)
include(QuadsagDependencies)
include(QuadsagSubdirs)

add_subdirectory(lcmtypes)
add_subdirectory(libs)
add_subdirectory(sim)
add_subdirectory(procs)
add_subdirectory(tools)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

include(QuadsagPackage)
