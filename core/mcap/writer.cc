#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/files.h"
#include "core/mcap/compression.h"
#include "core/mcap/mcap.h"
#include "core/mcap/records.h"

namespace clrvis::mcap {

using namespace internal;

struct McapWriter::Impl {
  WriterOptions options;
  std::string path;
  int fd = -1;
  uint64_t offset = 0;    // bytes written to the file
  uint32_t data_crc = 0;  // CRC of everything before Data End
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
    std::string stored;
    const std::string& compression = options.compression;
    CLRVIS_RETURN_IF_ERROR(Compress(compression, raw, &stored));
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
  if (!KnownCompression(options.compression)) {
    return InvalidArgument("MCAP compression '" + options.compression +
                           "' is not supported here: \"zstd\", \"lz4\" or \"\"");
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

}  // namespace clrvis::mcap
