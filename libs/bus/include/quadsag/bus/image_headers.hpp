// The size an encoded image claims, read from its header without decoding it: what the bus
// validator checks a compressed CAMERA frame against (its intrinsics), and what a decoder checks
// before it allocates (a frame that claims 60000 x 60000 is refused, not decoded).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace quadsag::bus {

struct ImageHeader {
  int width = 0;
  int height = 0;
  int channels = 0;   // JPEG: components (3 for colour); PNG: from the colour type
  int bit_depth = 0;  // bits per sample
};

// A baseline or progressive JPEG (SOF0-SOF15): false with *why when the bytes are no JPEG or end
// before a frame header.
bool ReadJpegHeader(const uint8_t* data, std::size_t size, ImageHeader* header, std::string* why);

// A PNG (signature, then IHDR): false with *why when the bytes are no PNG.
bool ReadPngHeader(const uint8_t* data, std::size_t size, ImageHeader* header, std::string* why);

}  // namespace quadsag::bus
