// libFuzzer target for the PNG of a LabelFrame (core/image.h), decoded as the embedder decodes
// a frame (at most 64 pixels a side here, as a small config's image_size). A crash, a
// sanitizer report, a timeout or an allocation above -malloc_limit_mb is a finding; an error
// Status is the expected answer.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/image.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> png(data, data + size);
  const auto image = clrvis::DecodePng(png, 64);
  return image.ok() && image->rgb.size() != static_cast<size_t>(image->width) * image->height * 3
             ? 1
             : 0;
}
