// BinaryWriter / BinaryReader: a little-endian, length-prefixed binary format for checkpoints.
// The writer builds the bytes in memory and commits them atomically (write to FILE.tmp, fsync,
// rename, fsync of the folder), so a crash leaves either the old file or the new one, never
// half of one; the file ends in a CRC-32 of its content and a tag, which FromFile checks (a
// damaged file is DataLoss). The reader bounds-checks every read and reports the first problem
// with the file's name and offset.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis {

class BinaryWriter {
 public:
  void U64(uint64_t v);
  void I64(int64_t v) { U64(static_cast<uint64_t>(v)); }
  void F64(double v);
  void Str(const std::string& s);
  void F32s(const float* data, size_t n);
  void F64s(const double* data, size_t n);
  template <typename V>
  void F32Vec(const V& v) {
    F32s(v.data(), static_cast<size_t>(v.size()));
  }
  template <typename V>
  void F64Vec(const V& v) {
    F64s(v.data(), static_cast<size_t>(v.size()));
  }

  const std::vector<uint8_t>& bytes() const { return bytes_; }
  // Atomically replaces `path` with the bytes written so far.
  Status CommitTo(const std::string& path) const;

 private:
  void Raw(const void* data, size_t n);
  std::vector<uint8_t> bytes_;
};

class BinaryReader {
 public:
  static StatusOr<BinaryReader> FromFile(const std::string& path);
  BinaryReader(std::vector<uint8_t> bytes, std::string name)
      : bytes_(std::move(bytes)), name_(std::move(name)) {}

  // Each read fails (and every later one too) past the end or on an implausible length.
  uint64_t U64();
  int64_t I64() { return static_cast<int64_t>(U64()); }
  double F64();
  std::string Str();
  std::vector<float> F32s();
  std::vector<double> F64s();
  // Reads a float vector that must have exactly n elements.
  bool F32sInto(float* out, size_t n, const char* what);
  bool F64sInto(double* out, size_t n, const char* what);

  // First error, naming the file, the offset and what was being read.
  const Status& status() const { return status_; }
  bool at_end() const { return pos_ == bytes_.size(); }
  void Fail(const std::string& what);

 private:
  bool Raw(void* out, size_t n, const char* what);
  template <typename T>
  std::vector<T> Vector(const char* what);
  template <typename T>
  bool VectorInto(T* out, size_t n, const char* what);

  std::vector<uint8_t> bytes_;
  std::string name_;
  size_t pos_ = 0;
  Status status_;
};

}  // namespace clrvis
