#include "quadsag/bus/image_headers.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace quadsag::bus {
namespace {

// SOI, an APP0 segment, then a baseline frame header of `width` x `height`, 3 components.
std::vector<uint8_t> JpegStart(int width, int height, uint8_t sof = 0xC0) {
  std::vector<uint8_t> b = {0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x10, 'J', 'F', 'I', 'F',
                            0,    1,    1,    0,    0,    1,    0,   1,   0,   0};
  const std::vector<uint8_t> frame = {0xFF,
                                      sof,
                                      0x00,
                                      0x11,
                                      8,
                                      static_cast<uint8_t>(height >> 8),
                                      static_cast<uint8_t>(height & 0xFF),
                                      static_cast<uint8_t>(width >> 8),
                                      static_cast<uint8_t>(width & 0xFF),
                                      3,
                                      1,
                                      0x22,
                                      0,
                                      2,
                                      0x11,
                                      1,
                                      3,
                                      0x11,
                                      1};
  b.insert(b.end(), frame.begin(), frame.end());
  return b;
}

std::vector<uint8_t> PngStart(uint32_t width, uint32_t height, uint8_t depth, uint8_t type) {
  std::vector<uint8_t> b = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n',
                            0,    0,   0,   13,  'I',  'H',  'D',  'R'};
  for (uint32_t v : {width, height})
    for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<uint8_t>(v >> s));
  for (uint8_t v : {depth, type, uint8_t{0}, uint8_t{0}, uint8_t{0}}) b.push_back(v);
  return b;
}

TEST(ImageHeaders, JpegFrameHeaderGivesSizeAndComponents) {
  ImageHeader h;
  std::string why;
  const auto jpeg = JpegStart(424, 240);
  ASSERT_TRUE(ReadJpegHeader(jpeg.data(), jpeg.size(), &h, &why)) << why;
  EXPECT_EQ(h.width, 424);
  EXPECT_EQ(h.height, 240);
  EXPECT_EQ(h.channels, 3);
  EXPECT_EQ(h.bit_depth, 8);
  const auto progressive = JpegStart(640, 480, 0xC2);
  ASSERT_TRUE(ReadJpegHeader(progressive.data(), progressive.size(), &h, &why)) << why;
  EXPECT_EQ(h.width, 640);
}

TEST(ImageHeaders, BadJpegsAreRefusedWithTheReason) {
  ImageHeader h;
  std::string why;
  std::vector<uint8_t> b = JpegStart(424, 240);
  b[1] = 0xD9;
  EXPECT_FALSE(ReadJpegHeader(b.data(), b.size(), &h, &why));
  EXPECT_EQ(why, "no JPEG start marker");
  b = JpegStart(424, 240);
  EXPECT_FALSE(ReadJpegHeader(b.data(), 24, &h, &why));  // cut inside the frame header
  EXPECT_EQ(why, "JPEG: a segment runs past the end of the data");
  b = JpegStart(424, 240);
  b[5] = 0xFF;  // APP0 claims 255 bytes
  EXPECT_FALSE(ReadJpegHeader(b.data(), b.size(), &h, &why));
  EXPECT_EQ(why, "JPEG: a segment runs past the end of the data");
  b = {0xFF, 0xD8, 0xFF, 0xDA, 0x00, 0x02};  // a scan before any frame header
  EXPECT_FALSE(ReadJpegHeader(b.data(), b.size(), &h, &why));
  EXPECT_EQ(why, "JPEG: no frame header");
  b = {0xFF, 0xD8, 0x12, 0x34, 0x00, 0x02};
  EXPECT_FALSE(ReadJpegHeader(b.data(), b.size(), &h, &why));
  EXPECT_EQ(why, "JPEG: no marker at byte 2");
  EXPECT_FALSE(ReadJpegHeader(nullptr, 0, &h, &why));
}

TEST(ImageHeaders, PngHeaderGivesSizeDepthAndChannels) {
  ImageHeader h;
  std::string why;
  const auto png = PngStart(424, 240, 16, 0);
  ASSERT_TRUE(ReadPngHeader(png.data(), png.size(), &h, &why)) << why;
  EXPECT_EQ(h.width, 424);
  EXPECT_EQ(h.height, 240);
  EXPECT_EQ(h.bit_depth, 16);
  EXPECT_EQ(h.channels, 1);
  const auto rgb = PngStart(8, 8, 8, 2);
  ASSERT_TRUE(ReadPngHeader(rgb.data(), rgb.size(), &h, &why)) << why;
  EXPECT_EQ(h.channels, 3);
}

TEST(ImageHeaders, BadPngsAreRefusedWithTheReason) {
  ImageHeader h;
  std::string why;
  auto b = PngStart(424, 240, 16, 0);
  EXPECT_FALSE(ReadPngHeader(b.data(), 20, &h, &why));
  EXPECT_EQ(why, "PNG: shorter than its signature and header");
  b[1] = 'J';
  EXPECT_FALSE(ReadPngHeader(b.data(), b.size(), &h, &why));
  EXPECT_EQ(why, "no PNG signature");
  b = PngStart(424, 240, 16, 0);
  b[12] = 'X';
  EXPECT_FALSE(ReadPngHeader(b.data(), b.size(), &h, &why));
  EXPECT_EQ(why, "PNG: the first chunk is not a 13-byte IHDR");
  b = PngStart(0, 240, 16, 0);
  EXPECT_FALSE(ReadPngHeader(b.data(), b.size(), &h, &why));
  EXPECT_EQ(why, "PNG: width or height out of range");
  b = PngStart(4, 4, 16, 5);
  EXPECT_FALSE(ReadPngHeader(b.data(), b.size(), &h, &why));
  EXPECT_EQ(why, "PNG: unknown colour type 5");
}

}  // namespace
}  // namespace quadsag::bus
