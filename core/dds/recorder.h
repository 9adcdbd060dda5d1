// Recorder: records the project's topics (all of them by default) to an MCAP capture
// (core/mcap/mcap.h): one reader per topic with the topic's own QoS, one channel per topic
// (metadata: its QoS kind), the IDL text as the omgidl schema of each type, each payload the
// serialized sample as sent (cdr), log time = arrival (system clock, ns), publish time = the
// writer's source timestamp. A chunk goes to disk at least every second, so a recorder killed
// outright leaves a file readable up to then; a stop drains what the readers already hold
// (acknowledged to their writers) into the capture before closing it. Runs on the thread that
// calls Run().
//
// Discovery that recovers: once it has discovered a participant of one of a run's nodes, it has
// to meet, within dds.discovery_deadline_s (core/dds/peer_watch.h), every node role that
// publishes a topic it records, on each such topic; past it, it makes a new participant (a DDS
// Security handshake that never finished stays unfinished in Fast DDS 2.9, and a capture would
// silently miss that role's samples), reads the old one on until the new one met them all, and
// records each writer's sample once (by its sequence number) though both received it.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/dds/participant.h"
#include "core/status.h"

namespace clrvis::dds {

struct RecorderOptions {
  ParticipantOptions participant;
  std::string out;                   // the capture (.mcap)
  std::vector<std::string> topics;   // empty: every topic a capture can hold
  std::string compression = "zstd";  // "zstd", "lz4" or "" (none)
  double duration_s = 0;             // stop after this long; 0: only when asked
};

class Recorder {
 public:
  // An unknown topic is an error that lists the topics a capture can hold.
  static StatusOr<std::unique_ptr<Recorder>> Open(const RecorderOptions& options);
  ~Recorder();
  // Until *stop turns true or the duration has passed; then drains and closes the capture.
  Status Run(const std::atomic<bool>* stop);
  size_t channels() const;
  uint64_t messages() const;
  // new participants made after a stalled discovery, and samples received again by one of them
  // (recorded once)
  int discovery_restarts() const;
  uint64_t repeated() const;

 private:
  struct Impl;
  struct Session;
  explicit Recorder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace clrvis::dds
