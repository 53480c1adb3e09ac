#include "quadsag/bus/image_headers.hpp"

namespace quadsag::bus {
namespace {

bool Fail(std::string* why, const std::string& reason) {
  if (why != nullptr) *why = reason;
  return false;
}

uint32_t Big16(const uint8_t* p) {
  return (uint32_t{p[0]} << 8) | p[1];
}
uint32_t Big32(const uint8_t* p) {
  return (Big16(p) << 16) | Big16(p + 2);
}

}  // namespace

bool ReadJpegHeader(const uint8_t* data, std::size_t size, ImageHeader* header, std::string* why) {
  if (size < 4 || data[0] != 0xFF || data[1] != 0xD8) return Fail(why, "no JPEG start marker");
  // Segments follow: FF <marker> <16-bit length including itself> <payload>. The frame header
  // (SOFn) comes before the scan; markers without a length (RSTn, TEM) cannot occur before it.
  std::size_t at = 2;
  while (at + 4 <= size) {
    if (data[at] != 0xFF) return Fail(why, "JPEG: no marker at byte " + std::to_string(at));
    const uint8_t marker = data[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    const std::size_t length = Big16(data + at + 2);
    if (length < 2 || at + 2 + length > size)
      return Fail(why, "JPEG: a segment runs past the end of the data");
    const bool sof =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (length < 8) return Fail(why, "JPEG: frame header too short");
      const uint8_t* p = data + at + 4;
      header->bit_depth = p[0];
      header->height = static_cast<int>(Big16(p + 1));
      header->width = static_cast<int>(Big16(p + 3));
      header->channels = p[5];
      return true;
    }
    if (marker == 0xDA || marker == 0xD9) break;  // scan or end before any frame header
    at += 2 + length;
  }
  return Fail(why, "JPEG: no frame header");
}

bool ReadPngHeader(const uint8_t* data, std::size_t size, ImageHeader* header, std::string* why) {
  static constexpr uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (size < 8 + 8 + 13) return Fail(why, "PNG: shorter than its signature and header");
  for (int i = 0; i < 8; ++i)
    if (data[i] != kSignature[i]) return Fail(why, "no PNG signature");
  const uint8_t* chunk = data + 8;
  if (Big32(chunk) != 13 || chunk[4] != 'I' || chunk[5] != 'H' || chunk[6] != 'D' ||
      chunk[7] != 'R')
    return Fail(why, "PNG: the first chunk is not a 13-byte IHDR");
  const uint8_t* ihdr = chunk + 8;
  const uint32_t width = Big32(ihdr), height = Big32(ihdr + 4);
  if (width == 0 || height == 0 || width > 0x7FFFFFFF || height > 0x7FFFFFFF)
    return Fail(why, "PNG: width or height out of range");
  header->width = static_cast<int>(width);
  header->height = static_cast<int>(height);
  header->bit_depth = ihdr[8];
  switch (ihdr[9]) {  // colour type
    case 0:
      header->channels = 1;
      break;  // grey
    case 2:
      header->channels = 3;
      break;  // RGB
    case 3:
      header->channels = 1;
      break;  // palette
    case 4:
      header->channels = 2;
      break;  // grey + alpha
    case 6:
      header->channels = 4;
      break;  // RGBA
    default:
      return Fail(why, "PNG: unknown colour type " + std::to_string(ihdr[9]));
  }
  return true;
}

}  // namespace quadsag::bus
