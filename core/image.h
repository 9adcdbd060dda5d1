// Image: an 8-bit RGB raster, top row first, and its PNG encoding (OpenCV). Plain value type.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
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
// Width and height from a PNG's header (its signature and IHDR), without decoding it.
StatusOr<std::pair<int, int>> PngDimensions(const std::vector<uint8_t>& png);
// Only PNG, and only when its header's width and height are at most `max_side`: what is
// decoded is bounded before OpenCV allocates for it.
inline constexpr int kMaxPngSide = 2048;
StatusOr<Image> DecodePng(const std::vector<uint8_t>& png, int max_side = kMaxPngSide);
Status WritePng(const Image& image, const std::string& path);

}  // namespace clrvis
