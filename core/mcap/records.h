// The MCAP record layer shared by the writer and the reader (core/mcap/writer.cc,
// reader.cc): the magic, the opcodes, the little-endian field encoding of the specification
// (Out) and its bounds-checked reading (In: every length is checked against the bytes that are
// there; the first problem is kept with its offset). Internal to core/mcap.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "core/crc32.h"

namespace clrvis::mcap::internal {

inline constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// little-endian field encoding of the spec
class Out {
 public:
  void U8(uint8_t v) { s_.push_back(static_cast<char>(v)); }
  void U16(uint16_t v) { Int(v, 2); }
  void U32(uint32_t v) { Int(v, 4); }
  void U64(uint64_t v) { Int(v, 8); }
  void Str(const std::string& v) {
    U32(static_cast<uint32_t>(v.size()));
    s_ += v;
  }
  void Raw(const std::string& v) { s_ += v; }
  void Map(const std::map<std::string, std::string>& m) {
    Out body;
    for (const auto& [k, v] : m) {
      body.Str(k);
      body.Str(v);
    }
    Str(body.s_);
  }
  // opcode, content length, content
  void Record(uint8_t op, const Out& content) {
    U8(op);
    U64(content.s_.size());
    s_ += content.s_;
  }
  std::string& str() { return s_; }
  const std::string& str() const { return s_; }

 private:
  void Int(uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) s_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  std::string s_;
};

// bounds-checked reading of the same encoding
class In {
 public:
  In(const std::string& bytes, size_t begin, size_t end, size_t base)
      : b_(&bytes), at_(begin), end_(end), base_(base) {}
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  size_t left() const { return end_ - at_; }
  size_t at() const { return at_; }
  uint8_t U8() { return static_cast<uint8_t>(Int(1)); }
  uint16_t U16() { return static_cast<uint16_t>(Int(2)); }
  uint32_t U32() { return static_cast<uint32_t>(Int(4)); }
  uint64_t U64() { return Int(8); }
  std::string Str() { return Bytes(U32()); }
  std::string Bytes(uint64_t n) {
    if (!Need(n)) return {};
    std::string out = b_->substr(at_, n);
    at_ += n;
    return out;
  }
  std::map<std::string, std::string> Map() {
    std::map<std::string, std::string> m;
    const uint32_t length = U32();
    if (!Need(length)) return m;
    In body(*b_, at_, at_ + length, base_);
    while (body.ok() && body.left() > 0) {
      std::string k = body.Str();
      std::string v = body.Str();
      m[k] = v;
    }
    if (!body.ok()) Fail(body.error());
    at_ += length;
    return m;
  }
  void Fail(const std::string& why) {
    if (error_.empty()) error_ = "offset " + std::to_string(base_ + at_) + ": " + why;
  }

 private:
  bool Need(uint64_t n) {
    if (!ok()) return false;
    if (n > left()) {
      Fail("a field of " + std::to_string(n) + " bytes where " + std::to_string(left()) +
           " are left");
      return false;
    }
    return true;
  }
  uint64_t Int(int bytes) {
    if (!Need(static_cast<uint64_t>(bytes))) return 0;
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) {
      v |= static_cast<uint64_t>(static_cast<uint8_t>((*b_)[at_ + i])) << (8 * i);
    }
    at_ += bytes;
    return v;
  }
  const std::string* b_;
  size_t at_, end_, base_;
  std::string error_;
};

inline uint32_t Crc(const std::string& s) { return Crc32(s.data(), s.size()); }

}  // namespace clrvis::mcap::internal
