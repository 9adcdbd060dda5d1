// Writes the PNG fuzzer's seed corpus: small frames of several sizes and colours from the
// project's own encoder. Usage: png_fuzz_seeds DIR
#include <cstdio>
#include <fstream>
#include <string>

#include "core/image.h"

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: png_fuzz_seeds DIR\n"), 2;
  int k = 0;
  for (int side : {1, 3, 8, 17}) {
    clrvis::Image image{side, side, std::vector<uint8_t>(static_cast<size_t>(side) * side * 3)};
    for (size_t i = 0; i < image.rgb.size(); ++i)
      image.rgb[i] = static_cast<uint8_t>(i * 37 + side);
    const auto png = clrvis::EncodePng(image);
    if (!png.ok()) return 1;
    std::ofstream(std::string(argv[1]) + "/frame" + std::to_string(k++) + ".png", std::ios::binary)
        .write(reinterpret_cast<const char*>(png->data()),
               static_cast<std::streamsize>(png->size()));
  }
  return 0;
}
