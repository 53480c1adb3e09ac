# Test support, never installed. quadsag::testing replaces the global operator new of the test
# binary that links it, so tests can assert that a control tick does not allocate.
if(NOT BUILD_TESTING)
  return()
endif()
add_library(quadsag_testing STATIC src/allocation_counter.cpp)
target_include_directories(quadsag_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadsag_testing PRIVATE quadsag_warnings)
add_library(quadsag::testing ALIAS quadsag_testing)
