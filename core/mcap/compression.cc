#include "core/mcap/compression.h"

#include <lz4frame.h>
#include <zstd.h>

#include <memory>

namespace clrvis::mcap::internal {
namespace {

bool DecompressZstd(const std::string& stored, uint64_t size, std::string* out) {
  std::unique_ptr<ZSTD_DStream, size_t (*)(ZSTD_DStream*)> stream(ZSTD_createDStream(),
                                                                  ZSTD_freeDStream);
  if (!stream || ZSTD_isError(ZSTD_initDStream(stream.get()))) return false;
  out->clear();
  std::string buffer(ZSTD_DStreamOutSize(), '\0');
  ZSTD_inBuffer in{stored.data(), stored.size(), 0};
  size_t hint = 1;  // 0 once a frame is complete
  while (in.pos < in.size || hint != 0) {
    ZSTD_outBuffer o{buffer.data(), buffer.size(), 0};
    hint = ZSTD_decompressStream(stream.get(), &o, &in);
    if (ZSTD_isError(hint) || out->size() + o.pos > size) return false;
    out->append(buffer.data(), o.pos);
    if (o.pos == 0 && in.pos == in.size && hint != 0) return false;  // a frame cut short
  }
  return out->size() == size;
}

bool DecompressLz4(const std::string& stored, uint64_t size, std::string* out) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) return false;
  std::unique_ptr<LZ4F_dctx, LZ4F_errorCode_t (*)(LZ4F_dctx*)> context(
      raw, LZ4F_freeDecompressionContext);
  out->clear();
  std::string buffer(64 << 10, '\0');
  const char* next = stored.data();
  size_t left = stored.size();
  size_t hint = 1;  // 0 once the frame is complete
  while (left > 0 && hint != 0) {
    size_t produced = buffer.size();
    size_t consumed = left;
    hint = LZ4F_decompress(context.get(), buffer.data(), &produced, next, &consumed, nullptr);
    if (LZ4F_isError(hint) || out->size() + produced > size) return false;
    out->append(buffer.data(), produced);
    next += consumed;
    left -= consumed;
    if (consumed == 0 && produced == 0) return false;
  }
  // the frame may still hold output once all its input is in
  while (hint != 0) {
    size_t produced = buffer.size();
    size_t consumed = 0;
    hint = LZ4F_decompress(context.get(), buffer.data(), &produced, next, &consumed, nullptr);
    if (LZ4F_isError(hint) || out->size() + produced > size || produced == 0) return false;
    out->append(buffer.data(), produced);
  }
  return left == 0 && out->size() == size;
}

}  // namespace

bool KnownCompression(const std::string& compression) {
  return compression.empty() || compression == "zstd" || compression == "lz4";
}

Status Compress(const std::string& compression, const std::string& raw, std::string* stored) {
  if (compression.empty()) {
    *stored = raw;
  } else if (compression == "zstd") {
    stored->resize(ZSTD_compressBound(raw.size()));
    const size_t n = ZSTD_compress(stored->data(), stored->size(), raw.data(), raw.size(), 3);
    if (ZSTD_isError(n)) return Internal(std::string("zstd: ") + ZSTD_getErrorName(n));
    stored->resize(n);
  } else if (compression == "lz4") {
    LZ4F_preferences_t preferences = LZ4F_INIT_PREFERENCES;
    preferences.frameInfo.contentSize = raw.size();
    stored->resize(LZ4F_compressFrameBound(raw.size(), &preferences));
    const size_t n =
        LZ4F_compressFrame(stored->data(), stored->size(), raw.data(), raw.size(), &preferences);
    if (LZ4F_isError(n)) return Internal(std::string("lz4: ") + LZ4F_getErrorName(n));
    stored->resize(n);
  } else {
    return InvalidArgument("MCAP compression '" + compression +
                           "' is not supported here: \"zstd\", \"lz4\" or \"\"");
  }
  return Status::Ok();
}

bool Decompress(const std::string& compression, const std::string& stored, uint64_t size,
                std::string* out) {
  if (compression.empty()) {
    if (stored.size() != size) return false;
    *out = stored;
    return true;
  }
  if (compression == "zstd") return DecompressZstd(stored, size, out);
  if (compression == "lz4") return DecompressLz4(stored, size, out);
  return false;
}

}  // namespace clrvis::mcap::internal
