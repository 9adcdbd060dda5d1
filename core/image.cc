#include "core/image.h"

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

StatusOr<Image> DecodePng(const std::vector<uint8_t>& png) {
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
