#include "quadsag/camera_codec/codec.hpp"

#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "quadsag/bus/image_headers.hpp"
#include "quadsag/bus/validate.hpp"

namespace quadsag::camera_codec {
namespace {

bool Fail(std::string* why, const std::string& reason) {
  if (why != nullptr) *why = reason;
  return false;
}

int64_t Pixels(const camera_intrinsics_t& k) {
  return int64_t{k.width} * k.height;
}

bool RawSizesMatch(const camera_frame_t& f, std::string* why) {
  if (f.color_encoding != camera_frame_t::COLOR_RGB8 &&
      f.color_encoding != camera_frame_t::COLOR_BGR8)
    return Fail(why, "colour encoding " + std::to_string(f.color_encoding) + " is not raw");
  if (f.depth_encoding != camera_frame_t::DEPTH_U16_MM)
    return Fail(why, "depth encoding " + std::to_string(f.depth_encoding) + " is not raw");
  if (f.color_intrinsics.width <= 0 || f.color_intrinsics.height <= 0 ||
      static_cast<int64_t>(f.color.size()) != Pixels(f.color_intrinsics) * 3)
    return Fail(why, "colour bytes do not match width * height * 3 of color_intrinsics");
  if (f.depth_intrinsics.width <= 0 || f.depth_intrinsics.height <= 0 ||
      static_cast<int64_t>(f.depth.size()) != Pixels(f.depth_intrinsics) * 2)
    return Fail(why, "depth bytes do not match width * height * 2 of depth_intrinsics");
  return true;
}

// Copies everything but the two images.
void CopyHeader(const camera_frame_t& in, camera_frame_t* out) {
  out->utime = in.utime;
  out->frame_id = in.frame_id;
  out->color_intrinsics = in.color_intrinsics;
  out->depth_intrinsics = in.depth_intrinsics;
  out->depth_min = in.depth_min;
  out->depth_max = in.depth_max;
  std::memcpy(out->p_BC, in.p_BC, sizeof in.p_BC);
  std::memcpy(out->quat_BC, in.quat_BC, sizeof in.quat_BC);
  std::memcpy(out->p_WC, in.p_WC, sizeof in.p_WC);
  std::memcpy(out->quat_WC, in.quat_WC, sizeof in.quat_WC);
}

// Decodes an image file into `dst` (size and type set by the caller, over the frame's buffer):
// false unless it decodes to exactly that.
bool DecodeInto(const std::vector<uint8_t>& file, int flags, cv::Mat* scratch, cv::Mat dst) {
  const cv::Mat bytes(1, static_cast<int>(file.size()), CV_8UC1, const_cast<uint8_t*>(file.data()));
  *scratch = cv::imdecode(bytes, flags);
  if (scratch->empty() || scratch->size() != dst.size() || scratch->type() != dst.type())
    return false;
  scratch->copyTo(dst);
  return true;
}

}  // namespace

EncodeOptions EncodeOptions::JpegAndPng() {
  EncodeOptions o;
  o.color = "jpeg";
  o.depth = "png";
  return o;
}

bool EncodeOptions::IsValid(std::string* error) const {
  if (color != "raw" && color != "jpeg")
    return Fail(error, "color: '" + color + "' is not one of raw, jpeg");
  if (depth != "raw" && depth != "png")
    return Fail(error, "depth: '" + depth + "' is not one of raw, png");
  if (jpeg_quality < 1 || jpeg_quality > 100)
    return Fail(error, "jpeg_quality: " + std::to_string(jpeg_quality) + " is outside [1, 100]");
  if (png_level < 0 || png_level > 9)
    return Fail(error, "png_level: " + std::to_string(png_level) + " is outside [0, 9]");
  return true;
}

bool IsRaw(const camera_frame_t& f) {
  return (f.color_encoding == camera_frame_t::COLOR_RGB8 ||
          f.color_encoding == camera_frame_t::COLOR_BGR8) &&
         f.depth_encoding == camera_frame_t::DEPTH_U16_MM;
}

bool EncodeFrame(const camera_frame_t& raw, const EncodeOptions& options, camera_frame_t* out,
                 std::string* why) {
  std::string bad;
  if (!options.IsValid(&bad)) return Fail(why, bad);
  if (!RawSizesMatch(raw, why)) return false;
  CopyHeader(raw, out);
  const camera_intrinsics_t& kc = raw.color_intrinsics;
  const camera_intrinsics_t& kd = raw.depth_intrinsics;
  try {
    if (options.color == "jpeg") {
      // OpenCV encodes BGR: RGB frames are swapped first.
      cv::Mat color(kc.height, kc.width, CV_8UC3, const_cast<uint8_t*>(raw.color.data()));
      cv::Mat bgr;
      if (raw.color_encoding == camera_frame_t::COLOR_RGB8) {
        cv::cvtColor(color, bgr, cv::COLOR_RGB2BGR);
      } else {
        bgr = color;
      }
      // Straight into the frame's buffer (std::vector<uchar>, capacity kept between calls).
      if (!cv::imencode(".jpg", bgr, out->color, {cv::IMWRITE_JPEG_QUALITY, options.jpeg_quality}))
        return Fail(why, "the JPEG encoder failed");
      out->color_encoding = camera_frame_t::COLOR_JPEG;
    } else {
      out->color = raw.color;
      out->color_encoding = raw.color_encoding;
    }
    if (options.depth == "png") {
      cv::Mat depth(kd.height, kd.width, CV_16UC1, const_cast<uint8_t*>(raw.depth.data()));
      if (!cv::imencode(".png", depth, out->depth,
                        {cv::IMWRITE_PNG_COMPRESSION, options.png_level}))
        return Fail(why, "the PNG encoder failed");
      out->depth_encoding = camera_frame_t::DEPTH_PNG_U16_MM;
    } else {
      out->depth = raw.depth;
      out->depth_encoding = raw.depth_encoding;
    }
  } catch (const cv::Exception& e) {
    return Fail(why, std::string("OpenCV: ") + e.what());
  }
  out->color_size = static_cast<int32_t>(out->color.size());
  out->depth_size = static_cast<int32_t>(out->depth.size());
  return true;
}

struct FrameDecoder::Workspace {
  camera_frame_t frame;
  cv::Mat decoded;
};

FrameDecoder::FrameDecoder() : ws_(std::make_unique<Workspace>()) {}
FrameDecoder::~FrameDecoder() = default;

const camera_frame_t* FrameDecoder::Raw(const camera_frame_t& in, std::string* why) {
  if (IsRaw(in)) return &in;
  camera_frame_t& out = ws_->frame;
  CopyHeader(in, &out);
  const camera_intrinsics_t& kc = in.color_intrinsics;
  const camera_intrinsics_t& kd = in.depth_intrinsics;
  auto fail = [&](const std::string& reason) -> const camera_frame_t* {
    Fail(why, reason);
    return nullptr;
  };
  // The workspace is sized from the intrinsics: bounded as the bus validator bounds them.
  for (const camera_intrinsics_t* k : {&kc, &kd}) {
    if (k->width <= 0 || k->height <= 0 || k->width > bus::kMaxImageSide ||
        k->height > bus::kMaxImageSide)
      return fail("image size " + std::to_string(k->width) + "x" + std::to_string(k->height) +
                  " outside 1-" + std::to_string(bus::kMaxImageSide) + " pixels a side");
  }
  try {
    if (in.color_encoding == camera_frame_t::COLOR_JPEG) {
      bus::ImageHeader h;
      std::string bad;
      if (!bus::ReadJpegHeader(in.color.data(), in.color.size(), &h, &bad))
        return fail("colour: " + bad);
      if (h.width != kc.width || h.height != kc.height || h.channels != 3)
        return fail("colour: the JPEG is " + std::to_string(h.width) + "x" +
                    std::to_string(h.height) + " with " + std::to_string(h.channels) +
                    " components, color_intrinsics say " + std::to_string(kc.width) + "x" +
                    std::to_string(kc.height) + " with 3");
      out.color.resize(static_cast<std::size_t>(Pixels(kc)) * 3);
      if (!DecodeInto(in.color, cv::IMREAD_COLOR, &ws_->decoded,
                      cv::Mat(kc.height, kc.width, CV_8UC3, out.color.data())))
        return fail("colour: the JPEG does not decode to its header's image");
      out.color_encoding = camera_frame_t::COLOR_BGR8;
    } else if (in.color_encoding == camera_frame_t::COLOR_RGB8 ||
               in.color_encoding == camera_frame_t::COLOR_BGR8) {
      out.color = in.color;
      out.color_encoding = in.color_encoding;
    } else {
      return fail("unknown colour encoding " + std::to_string(in.color_encoding));
    }
    if (in.depth_encoding == camera_frame_t::DEPTH_PNG_U16_MM) {
      bus::ImageHeader h;
      std::string bad;
      if (!bus::ReadPngHeader(in.depth.data(), in.depth.size(), &h, &bad))
        return fail("depth: " + bad);
      if (h.width != kd.width || h.height != kd.height || h.channels != 1 || h.bit_depth != 16)
        return fail("depth: the PNG is not a 16-bit grey image of depth_intrinsics' size");
      out.depth.resize(static_cast<std::size_t>(Pixels(kd)) * 2);
      if (!DecodeInto(in.depth, cv::IMREAD_UNCHANGED, &ws_->decoded,
                      cv::Mat(kd.height, kd.width, CV_16UC1, out.depth.data())))
        return fail("depth: the PNG does not decode to its header's image");
      out.depth_encoding = camera_frame_t::DEPTH_U16_MM;
    } else if (in.depth_encoding == camera_frame_t::DEPTH_U16_MM) {
      out.depth = in.depth;
      out.depth_encoding = in.depth_encoding;
    } else {
      return fail("unknown depth encoding " + std::to_string(in.depth_encoding));
    }
  } catch (const cv::Exception& e) {
    return fail(std::string("OpenCV: ") + e.what());
  }
  out.color_size = static_cast<int32_t>(out.color.size());
  out.depth_size = static_cast<int32_t>(out.depth.size());
  return &out;
}

}  // namespace quadsag::camera_codec
