#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/mcap/compression.h"
#include "core/mcap/mcap.h"
#include "core/mcap/records.h"

namespace clrvis::mcap {

using namespace internal;

// The bytes of the file: read with pread as needed, or held in memory (FromBytes).
class McapReader::Source {
 public:
  Source(int fd, uint64_t size) : fd_(fd), size_(size) {}
  explicit Source(std::string bytes) : bytes_(std::move(bytes)), size_(bytes_.size()) {}
  ~Source() {
    if (fd_ >= 0) ::close(fd_);
  }
  uint64_t size() const { return size_; }
  // `n` bytes at `offset` into *out (the caller has checked they are within the file).
  Status Read(uint64_t offset, uint64_t n, const std::string& name, std::string* out) const {
    if (offset > size_ || n > size_ - offset) {
      return InvalidArgument(name + ": offset " + std::to_string(offset) + ": past the end");
    }
    if (fd_ < 0) {
      out->assign(bytes_, offset, n);
      return Status::Ok();
    }
    out->resize(n);
    uint64_t done = 0;
    while (done < n) {
      const ssize_t got =
          ::pread(fd_, out->data() + done, n - done, static_cast<off_t>(offset + done));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        return IoError("cannot read '" + name + "' at offset " + std::to_string(offset + done) +
                       ": " + (got < 0 ? std::strerror(errno) : "it got shorter"));
      }
      done += static_cast<uint64_t>(got);
    }
    return Status::Ok();
  }

 private:
  int fd_ = -1;
  std::string bytes_;
  uint64_t size_;
};

namespace {

uint64_t LittleEndian(const std::string& bytes, size_t at, int width) {
  uint64_t v = 0;
  for (int i = 0; i < width; ++i) {
    v |= static_cast<uint64_t>(static_cast<uint8_t>(bytes[at + i])) << (8 * i);
  }
  return v;
}

constexpr uint64_t kFooterRecord = 9 + 8 + 8 + 4;  // opcode, length, two offsets, CRC

}  // namespace

McapReader::~McapReader() = default;

StatusOr<std::unique_ptr<McapReader>> McapReader::Open(const std::string& path,
                                                       const ReaderLimits& limits) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return NotFound("cannot open '" + path + "': " + std::strerror(errno));
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return InvalidArgument("'" + path + "' is not a regular file");
  }
  return Start(std::make_unique<Source>(fd, static_cast<uint64_t>(st.st_size)), path, limits);
}

StatusOr<std::unique_ptr<McapReader>> McapReader::FromBytes(std::string bytes,
                                                            const std::string& name,
                                                            const ReaderLimits& limits) {
  return Start(std::make_unique<Source>(std::move(bytes)), name, limits);
}

StatusOr<std::unique_ptr<McapReader>> McapReader::Start(std::unique_ptr<Source> source,
                                                        const std::string& name,
                                                        const ReaderLimits& limits) {
  std::unique_ptr<McapReader> r(new McapReader());
  r->path_ = name;
  r->source_ = std::move(source);
  r->limits_ = limits;
  std::string magic;
  if (r->source_->size() < 8 || !r->source_->Read(0, 8, name, &magic).ok() ||
      magic != std::string(kMagic, 8)) {
    return InvalidArgument("'" + name + "' is not an MCAP file (no magic)");
  }
  CLRVIS_RETURN_IF_ERROR(r->ReadHeader());
  if (!r->truncation_.empty()) return r;  // cut short inside its Header
  if (!r->ReadSummary()) CLRVIS_RETURN_IF_ERROR(r->Scan());
  return r;
}

Status McapReader::ReadHeader() {
  data_start_ = data_end_ = 8;
  const uint64_t size = source_->size();
  if (size - 8 < 9) {
    truncation_ = "offset 8: a torn record header";
    return Status::Ok();
  }
  std::string head;
  CLRVIS_RETURN_IF_ERROR(source_->Read(8, 9, path_, &head));
  if (static_cast<uint8_t>(head[0]) != kHeader) {
    return InvalidArgument(path_ + ": offset 8: the first record is not a Header");
  }
  const uint64_t length = LittleEndian(head, 1, 8);
  if (length > size - 17) {
    truncation_ = "offset 8: a record of " + std::to_string(length) + " bytes where " +
                  std::to_string(size - 17) + " are left (the file was cut short)";
    return Status::Ok();
  }
  if (length > limits_.max_record) {
    return InvalidArgument(path_ + ": offset 8: a Header of " + std::to_string(length) +
                           " bytes, more than the limit");
  }
  std::string body;
  CLRVIS_RETURN_IF_ERROR(source_->Read(17, length, path_, &body));
  In rec(body, 0, body.size(), 17);
  profile_ = rec.Str();
  if (!rec.ok()) return InvalidArgument(path_ + ": " + rec.error());
  data_start_ = data_end_ = 17 + length;
  return Status::Ok();
}

bool McapReader::ReadSummary() {
  const uint64_t size = source_->size();
  if (size < data_start_ + kFooterRecord + 8) return false;
  const uint64_t footer_at = size - 8 - kFooterRecord;
  std::string tail;
  if (!source_->Read(footer_at, kFooterRecord + 8, path_, &tail).ok()) return false;
  if (tail.compare(kFooterRecord, 8, std::string(kMagic, 8)) != 0 ||
      static_cast<uint8_t>(tail[0]) != kFooter || LittleEndian(tail, 1, 8) != 20) {
    return false;  // no footer: a file cut short
  }
  const uint64_t summary_start = LittleEndian(tail, 9, 8);
  const uint32_t crc = static_cast<uint32_t>(LittleEndian(tail, 25, 4));
  if (summary_start < data_start_ || summary_start > footer_at ||
      footer_at - summary_start > limits_.max_summary) {
    return false;  // none (0), or not one to trust: the data section says what there is
  }
  std::string summary;
  if (!source_->Read(summary_start, footer_at - summary_start, path_, &summary).ok()) return false;
  if (crc != 0 && Crc32(tail.data(), 25, Crc(summary)) != crc) return false;
  bool statistics = false;
  In in(summary, 0, summary.size(), summary_start);
  while (in.ok() && in.left() > 0) {
    const uint8_t op = in.U8();
    const uint64_t length = in.U64();
    if (!in.ok() || length > in.left()) return false;
    const size_t body = in.at();
    In rec(summary, body, body + length, summary_start);
    if (op == kSchema || op == kChannel) {
      bool go_on = true;
      if (!ParseRecords(summary.substr(body - 9, 9 + length), summary_start + body - 9, nullptr,
                        &go_on)
               .ok()) {
        return false;
      }
    } else if (op == kStatistics) {
      Statistics& s = statistics_;
      s.message_count = rec.U64();
      rec.U16();  // schemas
      rec.U32();  // channels
      rec.U32();  // attachments
      rec.U32();  // metadata
      s.chunk_count = rec.U32();
      s.message_start_time = rec.U64();
      s.message_end_time = rec.U64();
      const std::string counts = rec.Str();
      In c(counts, 0, counts.size(), 0);
      while (c.ok() && c.left() > 0) {
        const uint16_t channel = c.U16();
        const uint64_t n = c.U64();
        if (c.ok()) s.channel_message_counts[channel] = n;
      }
      if (!rec.ok() || !c.ok()) return false;
      statistics = true;
    }
    In skip(summary, body, summary.size(), summary_start);
    skip.Bytes(length);
    in = skip;
  }
  if (!statistics) {  // counted by a scan instead, from nothing
    schemas_.clear();
    channels_.clear();
    statistics_ = Statistics();
    return false;
  }
  has_summary_ = true;
  data_end_ = summary_start;
  return true;
}

Status McapReader::Walk(uint64_t from, bool note,
                        const std::function<StatusOr<bool>(uint8_t, uint64_t, uint64_t)>& visit) {
  const uint64_t end = note ? source_->size() : data_end_;
  uint64_t at = from;
  bool ended = false;
  std::string head;
  while (at < end) {
    if (end - at < 9) {
      if (note) truncation_ = "offset " + std::to_string(at) + ": a torn record header";
      break;
    }
    CLRVIS_RETURN_IF_ERROR(source_->Read(at, 9, path_, &head));
    const uint8_t op = static_cast<uint8_t>(head[0]);
    const uint64_t length = LittleEndian(head, 1, 8);
    if (length > end - at - 9) {
      if (note) {
        truncation_ = "offset " + std::to_string(at) + ": a record of " + std::to_string(length) +
                      " bytes where " + std::to_string(end - at - 9) +
                      " are left (the file was cut short)";
      }
      break;
    }
    if (op == kDataEnd || op == kFooter) {
      ended = true;
      break;
    }
    CLRVIS_ASSIGN_OR_RETURN(const bool go_on, visit(op, at, length));
    if (!go_on) return Status::Ok();
    at += 9 + length;
  }
  if (note) {
    data_end_ = at;
    if (!ended && truncation_.empty()) {
      truncation_ = "the file ends at offset " + std::to_string(source_->size()) +
                    " with no Data End record or footer (it was cut short)";
    }
  }
  return Status::Ok();
}

Status McapReader::Scan() {
  return Walk(data_start_, /*note=*/true,
              [this](uint8_t op, uint64_t at, uint64_t length) -> StatusOr<bool> {
                bool go_on = true;
                if (op == kChunk) {
                  CLRVIS_RETURN_IF_ERROR(ReadChunk(at + 9, length, nullptr, &go_on));
                  ++statistics_.chunk_count;
                } else if (op == kSchema || op == kChannel || op == kMessage) {
                  if (length > limits_.max_record) {
                    return InvalidArgument(path_ + ": offset " + std::to_string(at) +
                                           ": a record of " + std::to_string(length) +
                                           " bytes, more than the limit");
                  }
                  std::string record;
                  CLRVIS_RETURN_IF_ERROR(source_->Read(at, 9 + length, path_, &record));
                  CLRVIS_RETURN_IF_ERROR(ParseRecords(record, at, nullptr, &go_on));
                }
                return true;
              });
}

Status McapReader::ReadChunk(uint64_t offset, uint64_t length,
                             const std::function<bool(const Message&)>* on_message, bool* go_on) {
  const std::string where = path_ + ": chunk at " + std::to_string(offset);
  // the fixed fields and the compression's name first: the sizes are checked before the data
  // is read
  constexpr uint64_t kFixed = 8 + 8 + 8 + 4 + 4;
  if (length < kFixed + 8) return InvalidArgument(where + ": shorter than its fields");
  std::string fields;
  CLRVIS_RETURN_IF_ERROR(source_->Read(offset, kFixed, path_, &fields));
  const uint64_t uncompressed_size = LittleEndian(fields, 16, 8);
  const uint32_t crc = static_cast<uint32_t>(LittleEndian(fields, 24, 4));
  const uint64_t name_length = LittleEndian(fields, 28, 4);
  if (name_length > 64 || kFixed + name_length + 8 > length) {
    return InvalidArgument(where + ": a compression name of " + std::to_string(name_length) +
                           " bytes");
  }
  std::string rest;
  CLRVIS_RETURN_IF_ERROR(source_->Read(offset + kFixed, name_length + 8, path_, &rest));
  const std::string compression = rest.substr(0, name_length);
  const uint64_t stored_size = LittleEndian(rest, name_length, 8);
  const uint64_t stored_at = offset + kFixed + name_length + 8;
  if (stored_size > length - (kFixed + name_length + 8)) {
    return InvalidArgument(where + ": " + std::to_string(stored_size) +
                           " stored bytes where the record holds fewer");
  }
  if (uncompressed_size > limits_.max_chunk_uncompressed || stored_size > limits_.max_record) {
    return InvalidArgument(where + " declares " + std::to_string(uncompressed_size) + " (" +
                           std::to_string(stored_size) + " stored) bytes, more than the limit");
  }
  if (!KnownCompression(compression)) {
    return InvalidArgument(where + ": compression '" + compression + "' is not supported");
  }
  std::string stored;
  CLRVIS_RETURN_IF_ERROR(source_->Read(stored_at, stored_size, path_, &stored));
  std::string records;
  if (compression.empty()) {
    records = std::move(stored);
  } else if (!Decompress(compression, stored, uncompressed_size, &records)) {
    return InvalidArgument(where + ": " + compression +
                           " data does not decompress to its declared size");
  }
  if (records.size() != uncompressed_size || (crc != 0 && Crc(records) != crc)) {
    return InvalidArgument(where + ": its records do not match their size and CRC");
  }
  return ParseRecords(records, offset, on_message, go_on);
}

Status McapReader::ParseRecords(const std::string& bytes, uint64_t base,
                                const std::function<bool(const Message&)>* on_message,
                                bool* go_on) {
  In in(bytes, 0, bytes.size(), base);
  while (in.ok() && in.left() > 0 && *go_on) {
    const uint8_t op = in.U8();
    const uint64_t length = in.U64();
    if (!in.ok() || length > in.left()) {
      in.Fail("a record longer than what holds it");
      break;
    }
    const size_t body = in.at();
    In rec(bytes, body, body + length, base);
    if (op == kSchema) {
      Schema s;
      s.id = rec.U16();
      s.name = rec.Str();
      s.encoding = rec.Str();
      s.data = rec.Str();
      if (rec.ok() && s.id != 0) schemas_[s.id] = s;
    } else if (op == kChannel) {
      Channel c;
      c.id = rec.U16();
      c.schema_id = rec.U16();
      c.topic = rec.Str();
      c.message_encoding = rec.Str();
      c.metadata = rec.Map();
      if (rec.ok()) channels_[c.id] = c;
    } else if (op == kMessage) {
      Message m;
      m.channel_id = rec.U16();
      m.sequence = rec.U32();
      m.log_time = rec.U64();
      m.publish_time = rec.U64();
      if (rec.ok() && channels_.count(m.channel_id) == 0) {
        rec.Fail("a message on channel " + std::to_string(m.channel_id) + ", never declared");
      }
      m.data = rec.Bytes(rec.left());
      if (rec.ok()) {
        if (on_message != nullptr) {
          *go_on = (*on_message)(m);
        } else {
          Statistics& s = statistics_;
          if (s.message_count == 0 || m.log_time < s.message_start_time) {
            s.message_start_time = m.log_time;
          }
          if (s.message_count == 0 || m.log_time > s.message_end_time) {
            s.message_end_time = m.log_time;
          }
          ++s.message_count;
          ++s.channel_message_counts[m.channel_id];
        }
      }
    }
    if (!rec.ok()) return InvalidArgument(path_ + ": " + rec.error());
    In skip(bytes, body, bytes.size(), base);
    skip.Bytes(length);
    in = skip;
  }
  if (!in.ok()) return InvalidArgument(path_ + ": " + in.error());
  return Status::Ok();
}

Status McapReader::ReadMessages(const std::function<bool(const Message&)>& on_message) {
  bool go_on = true;
  return Walk(
      data_start_, /*note=*/false, [&](uint8_t op, uint64_t at, uint64_t length) -> StatusOr<bool> {
        if (op == kChunk) {
          CLRVIS_RETURN_IF_ERROR(ReadChunk(at + 9, length, &on_message, &go_on));
        } else if (op == kSchema || op == kChannel || op == kMessage) {
          if (length > limits_.max_record) {
            return InvalidArgument(path_ + ": offset " + std::to_string(at) + ": a record of " +
                                   std::to_string(length) + " bytes, more than the limit");
          }
          std::string record;
          CLRVIS_RETURN_IF_ERROR(source_->Read(at, 9 + length, path_, &record));
          CLRVIS_RETURN_IF_ERROR(ParseRecords(record, at, &on_message, &go_on));
        }
        return go_on;
      });
}

}  // namespace clrvis::mcap
