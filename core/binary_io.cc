#include "core/binary_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "core/crc32.h"
#include "core/files.h"

namespace clrvis {

void BinaryWriter::Raw(const void* data, size_t n) {
  const auto* p = static_cast<const uint8_t*>(data);
  bytes_.insert(bytes_.end(), p, p + n);
}
void BinaryWriter::U64(uint64_t v) { Raw(&v, sizeof(v)); }
void BinaryWriter::F64(double v) { Raw(&v, sizeof(v)); }
void BinaryWriter::Str(const std::string& s) {
  U64(s.size());
  Raw(s.data(), s.size());
}
void BinaryWriter::F32s(const float* data, size_t n) {
  U64(n);
  Raw(data, n * sizeof(float));
}
void BinaryWriter::F64s(const double* data, size_t n) {
  U64(n);
  Raw(data, n * sizeof(double));
}

namespace {
constexpr char kSealTag[8] = {'C', 'L', 'R', 'V', 'C', 'R', 'C', '1'};
constexpr size_t kSealBytes = 4 + sizeof(kSealTag);  // CRC-32 of the content, then the tag
constexpr size_t kMaxFileBytes = size_t{1} << 30;
}  // namespace

Status BinaryWriter::CommitTo(const std::string& path) const {
  std::vector<uint8_t> sealed = bytes_;
  const uint32_t crc = Crc32(bytes_.data(), bytes_.size());
  const auto* c = reinterpret_cast<const uint8_t*>(&crc);
  sealed.insert(sealed.end(), c, c + 4);
  sealed.insert(sealed.end(), kSealTag, kSealTag + sizeof(kSealTag));
  return ReplaceFile(path, sealed.data(), sealed.size());
}

StatusOr<BinaryReader> BinaryReader::FromFile(const std::string& path) {
  if (!PathExists(path)) return NotFound("cannot open '" + path + "'");
  CLRVIS_ASSIGN_OR_RETURN(const std::string text, ReadFileUpTo(path, kMaxFileBytes));
  const size_t n = text.size();
  if (n < kSealBytes ||
      text.compare(n - sizeof(kSealTag), sizeof(kSealTag), kSealTag, sizeof(kSealTag)) != 0) {
    return DataLoss("'" + path + "' does not end in its checksum: it is damaged, cut short, " +
                    "or was written by a clrvis older than its checksums");
  }
  uint32_t crc = 0;
  std::memcpy(&crc, text.data() + n - kSealBytes, 4);
  if (Crc32(text.data(), n - kSealBytes) != crc) {
    return DataLoss("'" + path + "' does not match its checksum: it is damaged");
  }
  return BinaryReader(std::vector<uint8_t>(text.begin(), text.end() - kSealBytes), path);
}

void BinaryReader::Fail(const std::string& what) {
  if (status_.ok()) {
    status_ = InvalidArgument(name_ + ": offset " + std::to_string(pos_) + ": " + what);
  }
}

bool BinaryReader::Raw(void* out, size_t n, const char* what) {
  if (!status_.ok()) return false;
  if (n > bytes_.size() - pos_) {
    Fail(std::string("truncated while reading ") + what);
    return false;
  }
  if (n > 0) std::memcpy(out, bytes_.data() + pos_, n);  // an empty vector's data() may be null
  pos_ += n;
  return true;
}

uint64_t BinaryReader::U64() {
  uint64_t v = 0;
  Raw(&v, sizeof(v), "an integer");
  return v;
}

double BinaryReader::F64() {
  double v = 0;
  Raw(&v, sizeof(v), "a number");
  return v;
}

std::string BinaryReader::Str() {
  const uint64_t n = U64();
  if (n > bytes_.size() - pos_) {
    Fail("string length " + std::to_string(n) + " runs past the end");
    return {};
  }
  std::string s(n, '\0');
  Raw(s.data(), n, "a string");
  return s;
}

template <typename T>
std::vector<T> BinaryReader::Vector(const char* what) {
  const uint64_t n = U64();
  if (n > (bytes_.size() - pos_) / sizeof(T)) {
    Fail("vector length " + std::to_string(n) + " runs past the end");
    return {};
  }
  std::vector<T> v(n);
  Raw(v.data(), n * sizeof(T), what);
  return v;
}

template <typename T>
bool BinaryReader::VectorInto(T* out, size_t n, const char* what) {
  const std::vector<T> v = Vector<T>(what);
  if (!status_.ok()) return false;
  if (v.size() != n) {
    Fail(std::string(what) + " has " + std::to_string(v.size()) + " values, expected " +
         std::to_string(n));
    return false;
  }
  std::copy(v.begin(), v.end(), out);
  return true;
}

std::vector<float> BinaryReader::F32s() { return Vector<float>("floats"); }
std::vector<double> BinaryReader::F64s() { return Vector<double>("doubles"); }
bool BinaryReader::F32sInto(float* out, size_t n, const char* what) {
  return VectorInto(out, n, what);
}
bool BinaryReader::F64sInto(double* out, size_t n, const char* what) {
  return VectorInto(out, n, what);
}

}  // namespace clrvis
