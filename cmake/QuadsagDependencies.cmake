# Dependencies every part of QuadSAG shares. Heavy ones (OpenCV, PCL, ODE, Ceres) are found by
# the libraries that need them, so a partial build stays fast.
find_package(PkgConfig REQUIRED)
# LCM 1.3.1 on Debian ships only a pkg-config file.
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET GLOBAL lcm)
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(QUADSAG_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
