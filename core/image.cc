#include "core/image.h"

#include <algorithm>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace clrvis {

StatusOr<std::vector<uint8_t>> EncodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
    return InvalidArgument("image of " + std::to_string(image.width) + "x" +
                           std::to_string(image.height) + " has " +
                           std::to_string(image.rgb.size()) + " bytes, expected w*h*3");
  }
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<uint8_t> png;
  // compression 1: frames are small; speed matters more than the last few bytes
  if (!cv::imencode(".png", bgr, png, {cv::IMWRITE_PNG_COMPRESSION, 1})) {
    return Internal("OpenCV could not encode a PNG");
  }
  return png;
}

StatusOr<std::pair<int, int>> PngDimensions(const std::vector<uint8_t>& png) {
  static const uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  // signature, then the IHDR chunk: length 13, type, width and height (big-endian)
  if (png.size() < 24 || !std::equal(kSignature, kSignature + 8, png.begin()) ||
      !std::equal(png.begin() + 12, png.begin() + 16, "IHDR")) {
    return InvalidArgument("not a PNG image (no PNG signature and IHDR header)");
  }
  const auto be32 = [&png](size_t at) {
    return uint32_t{png[at]} << 24 | uint32_t{png[at + 1]} << 16 | uint32_t{png[at + 2]} << 8 |
           uint32_t{png[at + 3]};
  };
  const uint32_t width = be32(16), height = be32(20);
  if (width == 0 || height == 0 || width > (1u << 30) || height > (1u << 30)) {
    return InvalidArgument("PNG header with an impossible size " + std::to_string(width) + "x" +
                           std::to_string(height));
  }
  return std::make_pair(static_cast<int>(width), static_cast<int>(height));
}

StatusOr<Image> DecodePng(const std::vector<uint8_t>& png, int max_side) {
  CLRVIS_ASSIGN_OR_RETURN(const auto size, PngDimensions(png));
  if (size.first > max_side || size.second > max_side) {
    return InvalidArgument("PNG image of " + std::to_string(size.first) + "x" +
                           std::to_string(size.second) + " pixels: at most " +
                           std::to_string(max_side) + " a side is decoded");
  }
  cv::Mat bgr;
  try {
    bgr = cv::imdecode(png, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return InvalidArgument(std::string("not a decodable image: ") + e.what());
  }
  if (bgr.empty()) return InvalidArgument("not a decodable PNG image");
  Image image;
  image.width = bgr.cols;
  image.height = bgr.rows;
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  image.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
  return image;
}

Status WritePng(const Image& image, const std::string& path) {
  CLRVIS_ASSIGN_OR_RETURN(std::vector<uint8_t> png, EncodePng(image));
  std::ofstream out(path, std::ios::binary);
  if (!out) return IoError("cannot open '" + path + "' for writing");
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  if (!out) return IoError("cannot write '" + path + "'");
  return Status::Ok();
}

}  // namespace clrvis
