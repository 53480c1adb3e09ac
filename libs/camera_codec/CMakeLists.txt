# CAMERA frames compressed on the wire: JPEG colour, 16-bit PNG depth (OpenCV's codecs). The
# driver encodes, every consumer decodes at its edge.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

quadsag_add_library(camera_codec
  SOURCES src/codec.cpp
  PUBLIC_DEPS quadsag::lcmtypes
  PRIVATE_DEPS quadsag::bus opencv_core opencv_imgproc opencv_imgcodecs)

quadsag_add_test(camera_codec_test SOURCES test/codec_test.cpp
  DEPS quadsag::camera_codec quadsag::bus LABELS unit)

quadsag_add_benchmark(camera_codec_benchmark SOURCES benchmark/codec_benchmark.cpp
  DEPS quadsag::camera_codec)
