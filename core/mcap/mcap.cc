#include "core/mcap/mcap.h"

#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/crc32.h"
#include "core/files.h"

namespace clrvis::mcap {
namespace {

constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05,
  kChunk = 0x06, kMessageIndex = 0x07, kChunkIndex = 0x08, kStatistics = 0x0B,
  kSummaryOffset = 0x0E, kDataEnd = 0x0F,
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

uint32_t Crc(const std::string& s) { return Crc32(s.data(), s.size()); }

}  // namespace

// --- writer -----------------------------------------------------------------------------------

struct McapWriter::Impl {
  WriterOptions options;
  std::string path;
  int fd = -1;
  uint64_t offset = 0;       // bytes written to the file
  uint32_t data_crc = 0;     // CRC of everything before Data End
  bool closed = false;
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<bool> schema_in_chunk, channel_in_chunk;  // written into the open chunk yet?
  std::vector<std::string> chunk_indexes;               // encoded Chunk Index records
  Statistics stats;
  // the open chunk
  Out chunk;
  uint64_t chunk_start = 0, chunk_end = 0;
  std::map<uint16_t, Out> chunk_message_index;  // per channel: (log_time, offset) pairs
  bool chunk_has_messages = false;

  Status Emit(const std::string& bytes) {
    CLRVIS_RETURN_IF_ERROR(WriteAll(fd, bytes.data(), bytes.size(), path));
    data_crc = Crc32(bytes.data(), bytes.size(), data_crc);
    offset += bytes.size();
    return Status::Ok();
  }

  void SchemaRecord(const Schema& s, Out* out) {
    Out r;
    r.U16(s.id);
    r.Str(s.name);
    r.Str(s.encoding);
    r.Str(s.data);
    out->Record(kSchema, r);
  }
  void ChannelRecord(const Channel& c, Out* out) {
    Out r;
    r.U16(c.id);
    r.U16(c.schema_id);
    r.Str(c.topic);
    r.Str(c.message_encoding);
    r.Map(c.metadata);
    out->Record(kChannel, r);
  }

  Status FlushChunk() {
    if (chunk.str().empty()) return Status::Ok();
    const std::string& raw = chunk.str();
    std::string stored = raw;
    std::string compression = options.compression;
    if (compression == "zstd") {
      stored.resize(ZSTD_compressBound(raw.size()));
      const size_t n = ZSTD_compress(stored.data(), stored.size(), raw.data(), raw.size(), 3);
      if (ZSTD_isError(n)) return Internal(std::string("zstd: ") + ZSTD_getErrorName(n));
      stored.resize(n);
    }
    Out c;
    c.U64(chunk_start);
    c.U64(chunk_end);
    c.U64(raw.size());
    c.U32(Crc(raw));
    c.Str(compression);
    c.U64(stored.size());
    c.Raw(stored);
    Out record;
    record.Record(kChunk, c);
    const uint64_t chunk_offset = offset;
    // the chunk and its message indexes go out in one write: a kill leaves it whole or torn
    Out indexes;
    std::map<uint16_t, uint64_t> index_offsets;
    for (auto& [channel, pairs] : chunk_message_index) {
      index_offsets[channel] = chunk_offset + record.str().size() + indexes.str().size();
      Out m;
      m.U16(channel);
      m.Str(pairs.str());
      indexes.Record(kMessageIndex, m);
    }
    CLRVIS_RETURN_IF_ERROR(Emit(record.str() + indexes.str()));
    Out ci;
    ci.U64(chunk_start);
    ci.U64(chunk_end);
    ci.U64(chunk_offset);
    ci.U64(record.str().size());
    Out offsets;
    for (const auto& [channel, at] : index_offsets) {
      offsets.U16(channel);
      offsets.U64(at);
    }
    ci.Str(offsets.str());
    ci.U64(indexes.str().size());
    ci.Str(compression);
    ci.U64(stored.size());
    ci.U64(raw.size());
    Out ci_record;
    ci_record.Record(kChunkIndex, ci);
    chunk_indexes.push_back(ci_record.str());
    ++stats.chunk_count;
    chunk = Out();
    chunk_message_index.clear();
    chunk_has_messages = false;
    schema_in_chunk.assign(schema_in_chunk.size(), false);
    channel_in_chunk.assign(channel_in_chunk.size(), false);
    return Status::Ok();
  }

  Status Finish() {
    if (closed) return Status::Ok();
    closed = true;
    CLRVIS_RETURN_IF_ERROR(FlushChunk());
    Out end;
    Out crc;
    crc.U32(data_crc);
    end.Record(kDataEnd, crc);
    CLRVIS_RETURN_IF_ERROR(Emit(end.str()));
    // summary: schemas, channels, chunk indexes, statistics, each group with its offset
    const uint64_t summary_start = offset;
    Out summary;
    std::vector<std::tuple<uint8_t, uint64_t, uint64_t>> groups;
    auto group = [&](uint8_t op, const std::function<void()>& write) {
      const uint64_t start = summary_start + summary.str().size();
      write();
      const uint64_t length = summary_start + summary.str().size() - start;
      if (length > 0) groups.emplace_back(op, start, length);
    };
    group(kSchema, [&] {
      for (const Schema& s : schemas) SchemaRecord(s, &summary);
    });
    group(kChannel, [&] {
      for (const Channel& c : channels) ChannelRecord(c, &summary);
    });
    group(kChunkIndex, [&] {
      for (const auto& ci : chunk_indexes) summary.Raw(ci);
    });
    group(kStatistics, [&] {
      Out s;
      s.U64(stats.message_count);
      s.U16(static_cast<uint16_t>(schemas.size()));
      s.U32(static_cast<uint32_t>(channels.size()));
      s.U32(0);  // attachments
      s.U32(0);  // metadata
      s.U32(stats.chunk_count);
      s.U64(stats.message_start_time);
      s.U64(stats.message_end_time);
      Out counts;
      for (const auto& [channel, n] : stats.channel_message_counts) {
        counts.U16(channel);
        counts.U64(n);
      }
      s.Str(counts.str());
      summary.Record(kStatistics, s);
    });
    const uint64_t offsets_start = summary_start + summary.str().size();
    for (const auto& [op, start, length] : groups) {
      Out so;
      so.U8(op);
      so.U64(start);
      so.U64(length);
      summary.Record(kSummaryOffset, so);
    }
    // the footer's CRC covers the summary and the footer up to the CRC field
    Out footer_head;
    footer_head.U8(kFooter);
    footer_head.U64(8 + 8 + 4);
    footer_head.U64(summary_start);
    footer_head.U64(offsets_start);
    const uint32_t summary_crc =
        Crc32(footer_head.str().data(), footer_head.str().size(), Crc(summary.str()));
    Out tail;
    tail.Raw(summary.str());
    tail.Raw(footer_head.str());
    tail.U32(summary_crc);
    tail.Raw(std::string(kMagic, 8));
    CLRVIS_RETURN_IF_ERROR(Emit(tail.str()));
    if (::fsync(fd) != 0 || ::close(fd) != 0) {
      fd = -1;
      return IoError("cannot close '" + path + "': " + std::strerror(errno));
    }
    fd = -1;
    return Status::Ok();
  }
};

McapWriter::McapWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

McapWriter::~McapWriter() {
  if (impl_ && !impl_->closed) (void)impl_->Finish();
  if (impl_ && impl_->fd >= 0) ::close(impl_->fd);
}

StatusOr<std::unique_ptr<McapWriter>> McapWriter::Open(const std::string& path,
                                                       const WriterOptions& options) {
  if (options.compression != "zstd" && !options.compression.empty()) {
    return InvalidArgument("MCAP compression '" + options.compression +
                           "' is not supported here: \"zstd\" or \"\"");
  }
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->path = path;
  impl->fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (impl->fd < 0) return IoError("cannot create '" + path + "': " + std::strerror(errno));
  Out head;
  head.Raw(std::string(kMagic, 8));
  Out h;
  h.Str(options.profile);
  h.Str(options.library);
  head.Record(kHeader, h);
  CLRVIS_RETURN_IF_ERROR(impl->Emit(head.str()));
  return std::unique_ptr<McapWriter>(new McapWriter(std::move(impl)));
}

StatusOr<uint16_t> McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                                         const std::string& data) {
  if (impl_->schemas.size() >= 65534) return FailedPrecondition("too many MCAP schemas");
  Schema s{static_cast<uint16_t>(impl_->schemas.size() + 1), name, encoding, data};
  impl_->schemas.push_back(s);
  impl_->schema_in_chunk.push_back(false);
  return s.id;
}

StatusOr<uint16_t> McapWriter::AddChannel(const std::string& topic, uint16_t schema_id,
                                          const std::string& message_encoding,
                                          const std::map<std::string, std::string>& metadata) {
  if (schema_id == 0 || schema_id > impl_->schemas.size()) {
    return InvalidArgument("no MCAP schema " + std::to_string(schema_id));
  }
  if (impl_->channels.size() >= 65535) return FailedPrecondition("too many MCAP channels");
  Channel c{static_cast<uint16_t>(impl_->channels.size()), schema_id, topic, message_encoding,
            metadata};
  impl_->channels.push_back(c);
  impl_->channel_in_chunk.push_back(false);
  return c.id;
}

Status McapWriter::Write(const Message& m) {
  Impl& w = *impl_;
  if (w.closed) return FailedPrecondition("the MCAP file is closed");
  if (m.channel_id >= w.channels.size()) {
    return InvalidArgument("no MCAP channel " + std::to_string(m.channel_id));
  }
  // a chunk is readable on its own: the schema and channel go into each chunk that uses them
  const Channel& c = w.channels[m.channel_id];
  if (!w.schema_in_chunk[c.schema_id - 1]) {
    w.SchemaRecord(w.schemas[c.schema_id - 1], &w.chunk);
    w.schema_in_chunk[c.schema_id - 1] = true;
  }
  if (!w.channel_in_chunk[c.id]) {
    w.ChannelRecord(c, &w.chunk);
    w.channel_in_chunk[c.id] = true;
  }
  Out& index = w.chunk_message_index[m.channel_id];
  index.U64(m.log_time);
  index.U64(w.chunk.str().size());
  Out r;
  r.U16(m.channel_id);
  r.U32(m.sequence);
  r.U64(m.log_time);
  r.U64(m.publish_time);
  r.Raw(m.data);
  w.chunk.Record(kMessage, r);
  if (!w.chunk_has_messages || m.log_time < w.chunk_start) w.chunk_start = m.log_time;
  if (!w.chunk_has_messages || m.log_time > w.chunk_end) w.chunk_end = m.log_time;
  w.chunk_has_messages = true;
  Statistics& s = w.stats;
  if (s.message_count == 0 || m.log_time < s.message_start_time) s.message_start_time = m.log_time;
  if (s.message_count == 0 || m.log_time > s.message_end_time) s.message_end_time = m.log_time;
  ++s.message_count;
  ++s.channel_message_counts[m.channel_id];
  if (w.chunk.str().size() >= w.options.chunk_size) return w.FlushChunk();
  return Status::Ok();
}

Status McapWriter::Flush() { return impl_->FlushChunk(); }

Status McapWriter::Close() { return impl_->Finish(); }

// --- reader -----------------------------------------------------------------------------------

StatusOr<std::unique_ptr<McapReader>> McapReader::Open(const std::string& path,
                                                       const ReaderLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound("cannot open '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return FromBytes(buffer.str(), path, limits);
}

StatusOr<std::unique_ptr<McapReader>> McapReader::FromBytes(std::string bytes,
                                                            const std::string& name,
                                                            const ReaderLimits& limits) {
  std::unique_ptr<McapReader> r(new McapReader());
  r->path_ = name;
  r->bytes_ = std::move(bytes);
  r->limits_ = limits;
  if (r->bytes_.size() < 8 || r->bytes_.compare(0, 8, std::string(kMagic, 8)) != 0) {
    return InvalidArgument("'" + name + "' is not an MCAP file (no magic)");
  }
  CLRVIS_RETURN_IF_ERROR(r->Scan());
  return r;
}

Status McapReader::Scan() {
  // the data section, record by record; the summary's copies add nothing for our writer's
  // files, and a file cut short has none
  In in(bytes_, 8, bytes_.size(), 0);
  bool first = true, saw_footer = false;
  while (in.left() > 0) {
    const size_t start = in.at();
    if (in.left() < 9) {
      truncation_ = "offset " + std::to_string(start) + ": a torn record header";
      break;
    }
    const uint8_t op = in.U8();
    const uint64_t length = in.U64();
    if (length > in.left()) {
      truncation_ = "offset " + std::to_string(start) + ": a record of " +
                    std::to_string(length) + " bytes where " + std::to_string(in.left()) +
                    " are left (the file was cut short)";
      break;
    }
    const size_t body = in.at();
    if (first && op != kHeader) {
      return InvalidArgument(path_ + ": offset 8: the first record is not a Header");
    }
    first = false;
    In rec(bytes_, body, body + length, 0);
    if (op == kHeader) {
      profile_ = rec.Str();
    } else if (op == kDataEnd || op == kFooter) {
      data_end_ = start;
      has_summary_ = op == kDataEnd;
      saw_footer = op == kFooter;
      break;
    } else {
      bool go_on = true;
      if (op == kChunk) {
        CLRVIS_RETURN_IF_ERROR(ReadChunk(body, length, nullptr, &go_on));
        ++statistics_.chunk_count;
      } else if (op == kSchema || op == kChannel || op == kMessage) {
        CLRVIS_RETURN_IF_ERROR(
            ParseRecords(bytes_.substr(start, 9 + length), start, nullptr, &go_on));
      }
    }
    if (!rec.ok()) return InvalidArgument(path_ + ": " + rec.error());
    In skip(bytes_, body, bytes_.size(), 0);
    skip.Bytes(length);
    in = skip;
    data_end_ = in.at();
  }
  if (data_end_ == 0) data_end_ = in.at();
  if (!has_summary_ && !saw_footer && truncation_.empty()) {
    truncation_ = "the file ends at offset " + std::to_string(bytes_.size()) +
                  " with no Data End record or footer (it was cut short)";
  }
  return Status::Ok();
}

Status McapReader::ReadChunk(size_t offset, size_t length,
                             const std::function<bool(const Message&)>* on_message, bool* go_on) {
  In c(bytes_, offset, offset + length, 0);
  c.U64();  // message start time
  c.U64();  // message end time
  const uint64_t uncompressed_size = c.U64();
  const uint32_t crc = c.U32();
  const std::string compression = c.Str();
  const uint64_t stored_size = c.U64();
  std::string stored = c.Bytes(stored_size);
  if (!c.ok()) return InvalidArgument(path_ + ": chunk at " + std::to_string(offset) + ": " + c.error());
  if (uncompressed_size > limits_.max_chunk_uncompressed) {
    return InvalidArgument(path_ + ": chunk at " + std::to_string(offset) + " declares " +
                           std::to_string(uncompressed_size) + " bytes, more than the limit");
  }
  std::string records;
  if (compression.empty()) {
    records = std::move(stored);
  } else if (compression == "zstd") {
    records.resize(uncompressed_size);
    const size_t n = ZSTD_decompress(records.data(), records.size(), stored.data(), stored.size());
    if (ZSTD_isError(n) || n != uncompressed_size) {
      return InvalidArgument(path_ + ": chunk at " + std::to_string(offset) +
                             ": zstd data does not decompress to its declared size");
    }
  } else {
    return InvalidArgument(path_ + ": chunk at " + std::to_string(offset) + ": compression '" +
                           compression + "' is not supported");
  }
  if (records.size() != uncompressed_size || (crc != 0 && Crc(records) != crc)) {
    return InvalidArgument(path_ + ": chunk at " + std::to_string(offset) +
                           ": its records do not match their size and CRC");
  }
  return ParseRecords(records, offset, on_message, go_on);
}

Status McapReader::ParseRecords(const std::string& bytes, size_t base,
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
  In in(bytes_, 8, data_end_, 0);
  bool go_on = true;
  while (in.left() >= 9 && go_on) {
    const size_t start = in.at();
    const uint8_t op = in.U8();
    const uint64_t length = in.U64();
    if (length > in.left()) break;  // the torn tail Scan() reported
    const size_t body = in.at();
    if (op == kChunk) {
      CLRVIS_RETURN_IF_ERROR(ReadChunk(body, length, &on_message, &go_on));
    } else if (op == kSchema || op == kChannel || op == kMessage) {
      CLRVIS_RETURN_IF_ERROR(
          ParseRecords(bytes_.substr(start, 9 + length), start, &on_message, &go_on));
    }
    In skip(bytes_, body, bytes_.size(), 0);
    skip.Bytes(length);
    in = In(bytes_, skip.at(), data_end_, 0);
  }
  return Status::Ok();
}

}  // namespace clrvis::mcap
