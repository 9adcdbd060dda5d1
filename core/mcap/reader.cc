#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

#include "core/files.h"
#include "core/mcap/mcap.h"
#include "core/mcap/records.h"

namespace clrvis::mcap {

using namespace internal;

namespace {

// Decompresses `stored` (zstd frames) into *out, which must come to exactly `size` bytes. The
// output grows only as the data produces it, never to the declared size up front: a chunk that
// declares more than it holds costs what it holds.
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

}  // namespace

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
      truncation_ = "offset " + std::to_string(start) + ": a record of " + std::to_string(length) +
                    " bytes where " + std::to_string(in.left()) +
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
  if (!c.ok())
    return InvalidArgument(path_ + ": chunk at " + std::to_string(offset) + ": " + c.error());
  if (uncompressed_size > limits_.max_chunk_uncompressed) {
    return InvalidArgument(path_ + ": chunk at " + std::to_string(offset) + " declares " +
                           std::to_string(uncompressed_size) + " bytes, more than the limit");
  }
  std::string records;
  if (compression.empty()) {
    records = std::move(stored);
  } else if (compression == "zstd") {
    if (!DecompressZstd(stored, uncompressed_size, &records)) {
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
