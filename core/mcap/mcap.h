// MCAP files (https://mcap.dev/spec), written and read here from the published specification:
// no MCAP C++ package exists in Debian. Used for topic captures (record / replay / tests).
//
// McapWriter: Header, then the data section as Chunks (schemas and channels in the chunk where
// they are first used, messages, zstd-compressed or not) each followed by its Message Index
// records, then Data End, a Summary section (every schema and channel, one Chunk Index per
// chunk, Statistics), Summary Offsets, the Footer and the closing magic. A chunk is written
// whole when it fills (or on Flush), so a file whose writer was killed holds every message up
// to its last complete chunk.
//
// McapReader: reads a file from disk as it goes (pread), one record and at most one chunk in
// memory at a time, so its memory does not grow with the file. With a whole file's summary
// (footer, summary CRC) it takes the schemas, channels and statistics from there without
// reading the data; a file without one (cut short) is scanned up to its last complete record,
// and says so. Every length is checked against the bytes that are there and every chunk's CRC
// as it is read, and chunks decompress by streaming with the declared size (at most
// ReaderLimits) as a hard bound: a corrupt, truncated or hostile file gives an error naming the
// offset, never a crash or an allocation larger than the limits.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis::mcap {

struct Schema {
  uint16_t id = 0;
  std::string name, encoding;  // e.g. "clrvis::msg::LabelFrame", "omgidl"
  std::string data;            // e.g. the IDL text
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic, message_encoding;  // e.g. "clrvis/LabelFrame", "cdr"
  std::map<std::string, std::string> metadata;
};

struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0, publish_time = 0;  // nanoseconds
  std::string data;
};

struct WriterOptions {
  std::string compression = "zstd";  // "zstd", "lz4" or "" (none)
  size_t chunk_size = 1 << 20;       // uncompressed bytes before a chunk is closed
  std::string profile;               // the Header's profile ("" for none)
  std::string library = "clrvis";
};

class McapWriter {
 public:
  static StatusOr<std::unique_ptr<McapWriter>> Open(const std::string& path,
                                                    const WriterOptions& options = {});
  ~McapWriter();  // closes (writes the summary) if Close() was not called
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  StatusOr<uint16_t> AddSchema(const std::string& name, const std::string& encoding,
                               const std::string& data);
  StatusOr<uint16_t> AddChannel(const std::string& topic, uint16_t schema_id,
                                const std::string& message_encoding,
                                const std::map<std::string, std::string>& metadata = {});
  Status Write(const Message& message);
  // Writes the open chunk out now (a reader of the file as it is sees everything so far).
  Status Flush();
  Status Close();

 private:
  struct Impl;
  explicit McapWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct Statistics {
  uint64_t message_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time = 0, message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

struct ReaderLimits {
  // a chunk declaring more is refused; our writer's chunks are 1 MiB (a larger message makes a
  // chunk of its own), and a chunk's memory grows only as its data decompresses
  uint64_t max_chunk_uncompressed = uint64_t{64} << 20;  // 64 MiB
  // a record outside chunks (and a chunk's stored bytes), and the summary section
  uint64_t max_record = uint64_t{64} << 20;
  uint64_t max_summary = uint64_t{64} << 20;
};

class McapReader {
 public:
  static StatusOr<std::unique_ptr<McapReader>> Open(const std::string& path,
                                                    const ReaderLimits& limits = {});
  // The same for a file's bytes already in memory; `name` is what errors call it.
  static StatusOr<std::unique_ptr<McapReader>> FromBytes(std::string bytes, const std::string& name,
                                                         const ReaderLimits& limits = {});
  ~McapReader();
  // Every message in file order (chunk by chunk); stops at the first error, or when the
  // callback returns false.
  Status ReadMessages(const std::function<bool(const Message&)>& on_message);

  const std::map<uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<uint16_t, Channel>& channels() const { return channels_; }
  // From the summary, or counted by a scan when the file has none.
  const Statistics& statistics() const { return statistics_; }
  const std::string& profile() const { return profile_; }
  // Empty for a whole file; else why reading stopped early (a file cut short).
  const std::string& truncation() const { return truncation_; }
  bool has_summary() const { return has_summary_; }

 private:
  class Source;  // the file (pread) or bytes in memory
  McapReader() = default;
  static StatusOr<std::unique_ptr<McapReader>> Start(std::unique_ptr<Source> source,
                                                     const std::string& name,
                                                     const ReaderLimits& limits);
  Status ReadHeader();
  bool ReadSummary();  // false: no usable summary (then Scan)
  Status Scan();       // the data section, record by record
  // Visits the data section's records from `from`: op, offset, body length; stops at Data End,
  // the footer, the first torn record (noted in truncation_ when `note`), or a false return.
  Status Walk(uint64_t from, bool note,
              const std::function<StatusOr<bool>(uint8_t, uint64_t, uint64_t)>& visit);
  // The chunk record's body at `offset`; messages to on_message (nullptr: count them)
  Status ReadChunk(uint64_t offset, uint64_t length,
                   const std::function<bool(const Message&)>* on_message, bool* go_on);
  Status ParseRecords(const std::string& bytes, uint64_t base,
                      const std::function<bool(const Message&)>* on_message, bool* go_on);

  std::string path_;
  std::unique_ptr<Source> source_;
  ReaderLimits limits_;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  Statistics statistics_;
  std::string profile_, truncation_;
  bool has_summary_ = false;
  uint64_t data_start_ = 0;  // the first record after the Header
  uint64_t data_end_ = 0;    // where the data section's records stop
};

}  // namespace clrvis::mcap
