// CAMERA frames compressed on the wire (sim/DRIVER_CONTRACT.md "Camera"): colour as JPEG, depth
// as a lossless 16-bit PNG, or raw. A driver encodes with EncodeFrame; every consumer turns any
// frame into a raw one at its edge with FrameDecoder, then works on raw pixels as before.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "quadsag/camera_frame_t.hpp"

namespace quadsag::camera_codec {

struct EncodeOptions {
  std::string color = "raw";  // raw | jpeg
  int jpeg_quality = 90;      // 1-100
  std::string depth = "raw";  // raw | png
  int png_level = 1;          // zlib level 0-9: 1 is fast and already most of the gain

  static EncodeOptions JpegAndPng();  // both images compressed, the other fields as above

  bool IsValid(std::string* error) const;
};

// Encodes a raw frame (RGB8 or BGR8 colour, U16_MM depth) into *out: every other field copied,
// the images encoded as `options` say. out's buffers keep their capacity from call to call.
// False with *why for a frame that is not raw or whose sizes do not match its intrinsics.
bool EncodeFrame(const camera_frame_t& raw, const EncodeOptions& options, camera_frame_t* out,
                 std::string* why);

// True when both images are raw (RGB8/BGR8 and U16_MM).
bool IsRaw(const camera_frame_t& frame);

// Turns any frame raw (JPEG colour to BGR8, PNG depth to U16_MM) in a workspace kept between
// frames. Each image's header is checked against the frame's intrinsics before it is decoded,
// so a frame claiming a huge image is refused without the memory.
class FrameDecoder {
 public:
  FrameDecoder();
  ~FrameDecoder();
  FrameDecoder(const FrameDecoder&) = delete;
  FrameDecoder& operator=(const FrameDecoder&) = delete;

  // `in` itself when it is raw (no copy), else the decoded frame held here (valid until the
  // next call). nullptr with *why when an image cannot be decoded.
  const camera_frame_t* Raw(const camera_frame_t& in, std::string* why);

 private:
  struct Workspace;
  std::unique_ptr<Workspace> ws_;
};

}  // namespace quadsag::camera_codec
