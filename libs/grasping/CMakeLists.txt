# Grasp-pose generator (GPD-style geometric pipeline): depth crop -> cloud -> filters, normals ->
# hand candidates -> geometric checks and antipodal scores -> optional Ceres refinement.
# PCL and Ceres stay private: users see Eigen, quadsag::model and the message types only.
find_package(PCL 1.13 REQUIRED COMPONENTS common filters features kdtree search)
find_package(Ceres REQUIRED)
find_package(OpenMP)

quadsag_add_library(grasping
  SOURCES src/params.cpp src/depth_cloud.cpp src/cloud_processing.cpp src/hand_search.cpp
          src/refine.cpp src/shape_fit.cpp src/shape_grasps.cpp src/grasp_generator.cpp
  PUBLIC_DEPS quadsag::model quadsag::lcmtypes Eigen3::Eigen
  PRIVATE_DEPS ${PCL_LIBRARIES} Ceres::ceres)
# PCL's headers are only needed by src/cloud_processing.cpp; keep them and their definitions private.
target_include_directories(quadsag_grasping SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(quadsag_grasping PRIVATE ${PCL_DEFINITIONS})
if(OpenMP_CXX_FOUND)
  target_link_libraries(quadsag_grasping PRIVATE OpenMP::OpenMP_CXX)
endif()

quadsag_add_test(grasping_test
  SOURCES test/depth_cloud_test.cpp test/params_test.cpp test/grasp_generator_test.cpp
          test/shape_grasps_test.cpp
  DEPS quadsag::grasping
  LABELS unit)

quadsag_add_benchmark(grasping_benchmark SOURCES benchmark/grasping_benchmark.cpp
  DEPS quadsag::grasping)
