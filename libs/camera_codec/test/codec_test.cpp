#include "quadsag/camera_codec/codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "quadsag/bus/validate.hpp"

namespace quadsag::camera_codec {
namespace {

// A frame like the simulator's: a floor gradient, a red box, a far wall; depth in mm with
// holes (0 = no measurement).
camera_frame_t SceneFrame(int w = 424, int h = 240) {
  camera_frame_t f{};
  f.utime = 1'234'567;
  f.frame_id = 42;
  camera_intrinsics_t k{};
  k.width = w, k.height = h, k.fx = 300, k.fy = 300, k.cx = w / 2.0, k.cy = h / 2.0;
  f.color_intrinsics = f.depth_intrinsics = k;
  f.color_encoding = camera_frame_t::COLOR_RGB8;
  f.depth_encoding = camera_frame_t::DEPTH_U16_MM;
  f.color.resize(static_cast<std::size_t>(w) * h * 3);
  f.depth.resize(static_cast<std::size_t>(w) * h * 2);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool box = x > w / 3 && x < w / 2 && y > h / 2 && y < 3 * h / 4;
      uint8_t* c = &f.color[(static_cast<std::size_t>(y) * w + x) * 3];
      c[0] = box ? 200 : static_cast<uint8_t>(80 + y / 4);
      c[1] = box ? 30 : static_cast<uint8_t>(90 + y / 4);
      c[2] = box ? 30 : static_cast<uint8_t>(100 + x / 8);
      const uint16_t mm = (x % 37 == 0 && y % 29 == 0)
                              ? 0
                              : static_cast<uint16_t>(box ? 900 : 3000 - 8 * y + x / 3);
      f.depth[(static_cast<std::size_t>(y) * w + x) * 2] = static_cast<uint8_t>(mm & 0xFF);
      f.depth[(static_cast<std::size_t>(y) * w + x) * 2 + 1] = static_cast<uint8_t>(mm >> 8);
    }
  }
  f.color_size = static_cast<int32_t>(f.color.size());
  f.depth_size = static_cast<int32_t>(f.depth.size());
  f.depth_min = 0.1, f.depth_max = 6.0;
  f.quat_BC[0] = f.quat_WC[0] = 1.0;
  f.p_WC[2] = 0.7;
  return f;
}

TEST(CameraCodec, CompressedFramesPassTheBusValidatorAndDecodeBack) {
  const camera_frame_t raw = SceneFrame();
  camera_frame_t wire;
  std::string why;
  ASSERT_TRUE(EncodeFrame(raw, EncodeOptions::JpegAndPng(), &wire, &why)) << why;
  EXPECT_EQ(wire.color_encoding, int{camera_frame_t::COLOR_JPEG});
  EXPECT_EQ(wire.depth_encoding, int{camera_frame_t::DEPTH_PNG_U16_MM});
  EXPECT_EQ(wire.color_size, static_cast<int32_t>(wire.color.size()));
  EXPECT_LT(wire.color.size() + wire.depth.size(), (raw.color.size() + raw.depth.size()) / 5)
      << "colour " << wire.color.size() << " B, depth " << wire.depth.size() << " B";
  EXPECT_TRUE(bus::Validate(wire, &why)) << why;
  EXPECT_FALSE(IsRaw(wire));

  FrameDecoder decoder;
  const camera_frame_t* back = decoder.Raw(wire, &why);
  ASSERT_NE(back, nullptr) << why;
  EXPECT_TRUE(IsRaw(*back));
  EXPECT_TRUE(bus::Validate(*back, &why)) << why;
  EXPECT_EQ(back->utime, raw.utime);
  EXPECT_EQ(back->frame_id, raw.frame_id);
  EXPECT_EQ(back->p_WC[2], raw.p_WC[2]);
  EXPECT_EQ(back->depth, raw.depth);  // lossless
  ASSERT_EQ(back->color_encoding, int{camera_frame_t::COLOR_BGR8});
  ASSERT_EQ(back->color.size(), raw.color.size());
  double error = 0;  // JPEG at quality 90: a few levels per channel on average
  for (std::size_t i = 0; i < raw.color.size(); i += 3)
    for (int c = 0; c < 3; ++c) error += std::abs(int{back->color[i + 2 - c]} - raw.color[i + c]);
  EXPECT_LT(error / static_cast<double>(raw.color.size()), 3.0);
}

TEST(CameraCodec, RawFramesPassThroughWithoutACopy) {
  const camera_frame_t raw = SceneFrame(64, 48);
  FrameDecoder decoder;
  std::string why;
  EXPECT_EQ(decoder.Raw(raw, &why), &raw);
  camera_frame_t same;
  ASSERT_TRUE(EncodeFrame(raw, EncodeOptions{}, &same, &why)) << why;  // raw to raw
  EXPECT_TRUE(IsRaw(same));
  EXPECT_EQ(same.color, raw.color);
  EXPECT_EQ(same.depth, raw.depth);
  EncodeOptions depth_only;
  depth_only.depth = "png";
  ASSERT_TRUE(EncodeFrame(raw, depth_only, &same, &why)) << why;
  EXPECT_EQ(same.color_encoding, int{camera_frame_t::COLOR_RGB8});
  const camera_frame_t* back = decoder.Raw(same, &why);
  ASSERT_NE(back, nullptr) << why;
  EXPECT_EQ(back->color, raw.color);
  EXPECT_EQ(back->depth, raw.depth);
}

TEST(CameraCodec, BadOptionsAndFramesAreRefusedWithTheReason) {
  std::string why;
  EncodeOptions o = EncodeOptions::JpegAndPng();
  o.jpeg_quality = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "jpeg_quality: 0 is outside [1, 100]");
  o = EncodeOptions::JpegAndPng();
  o.color = "webp";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "color: 'webp' is not one of raw, jpeg");

  camera_frame_t raw = SceneFrame(64, 48), out;
  raw.color.pop_back();
  EXPECT_FALSE(EncodeFrame(raw, EncodeOptions::JpegAndPng(), &out, &why));
  EXPECT_EQ(why, "colour bytes do not match width * height * 3 of color_intrinsics");
  camera_frame_t wire;
  ASSERT_TRUE(EncodeFrame(SceneFrame(64, 48), EncodeOptions::JpegAndPng(), &wire, &why)) << why;
  EXPECT_FALSE(EncodeFrame(wire, EncodeOptions::JpegAndPng(), &out, &why));  // encoded twice
  EXPECT_EQ(why, "colour encoding 2 is not raw");
}

TEST(CameraCodec, AFrameWhoseImagesDisagreeWithItsIntrinsicsIsNotDecoded) {
  camera_frame_t wire;
  std::string why;
  ASSERT_TRUE(EncodeFrame(SceneFrame(64, 48), EncodeOptions::JpegAndPng(), &wire, &why)) << why;
  FrameDecoder decoder;

  camera_frame_t bad = wire;
  bad.color_intrinsics.width = 65;  // the JPEG is 64 wide
  EXPECT_EQ(decoder.Raw(bad, &why), nullptr);
  EXPECT_EQ(why, "colour: the JPEG is 64x48 with 3 components, color_intrinsics say 65x48 with 3");
  EXPECT_FALSE(bus::Validate(bad, &why));
  EXPECT_NE(why.find("JPEG is not an 8-bit 3-component image"), std::string::npos) << why;

  bad = wire;
  bad.depth_intrinsics.height = 47;
  EXPECT_EQ(decoder.Raw(bad, &why), nullptr);
  EXPECT_EQ(why, "depth: the PNG is not a 16-bit grey image of depth_intrinsics' size");

  bad = wire;
  bad.depth.resize(bad.depth.size() / 2);  // cut: the header is fine, the data ends early
  bad.depth_size = static_cast<int32_t>(bad.depth.size());
  EXPECT_EQ(decoder.Raw(bad, &why), nullptr);
  EXPECT_EQ(why, "depth: the PNG does not decode to its header's image");

  bad = wire;
  bad.color[0] = 0x00;  // no JPEG start marker
  EXPECT_EQ(decoder.Raw(bad, &why), nullptr);
  EXPECT_EQ(why, "colour: no JPEG start marker");
  EXPECT_FALSE(bus::Validate(bad, &why));

  bad = wire;
  bad.color_intrinsics.width = bad.depth_intrinsics.width = 60000;  // never sized from this
  EXPECT_EQ(decoder.Raw(bad, &why), nullptr);
  EXPECT_EQ(why, "image size 60000x48 outside 1-4096 pixels a side");

  bad = wire;
  bad.depth_encoding = 7;
  EXPECT_EQ(decoder.Raw(bad, &why), nullptr);
  EXPECT_EQ(why, "unknown depth encoding 7");
}

}  // namespace
}  // namespace quadsag::camera_codec
