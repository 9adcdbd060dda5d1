// libFuzzer target for the point files `clrvis tsne` reads (embedder/npy.h): the first byte
// says .npy or CSV, the rest is the file. A crash, a sanitizer report, a timeout or an
// allocation above -malloc_limit_mb (a header asking for more than the file holds) is a
// finding; an error Status is the expected answer.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "embedder/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const std::string base = "/tmp/clrvis_matrix_fuzz_" + std::to_string(getpid());
  const std::string path = base + (data[0] % 2 == 0 ? ".npy" : ".csv");
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  const auto m = clrvis::ReadMatrix(path);
  return m.ok() && m->size() < 0 ? 1 : 0;
}
