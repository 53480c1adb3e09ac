# quadsag_add_subdirectories(): add every direct sub-folder that has a CMakeLists.txt, sorted,
# so a new library, process or tool is picked up by creating its folder. QUADSAG_SKIP (a list
# such as "libs/model;tools/top") leaves folders out of a developer's build.
set(QUADSAG_SKIP "" CACHE STRING "Sub-folders (relative to the top) to leave out of the build")
function(quadsag_add_subdirectories)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
       CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child ${children})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND
       EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${child})
      if(rel IN_LIST QUADSAG_SKIP)
        message(STATUS "quadsag: skipping ${rel} (QUADSAG_SKIP)")
        continue()
      endif()
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()
