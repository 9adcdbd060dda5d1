// Image: an 8-bit RGB raster, top row first, and its PNG encoding (OpenCV). Plain value type.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3, row-major, top row first

  uint8_t at(int x, int y, int c) const {
    return rgb[(static_cast<size_t>(y) * width + x) * 3 + c];
  }
};

StatusOr<std::vector<uint8_t>> EncodePng(const Image& image);
StatusOr<Image> DecodePng(const std::vector<uint8_t>& png);
Status WritePng(const Image& image, const std::string& path);

}  // namespace clrvis
