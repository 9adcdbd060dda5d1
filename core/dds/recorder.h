// Recorder: records the project's topics (all of them by default) to an MCAP capture
// (core/mcap/mcap.h): one reader per topic with the topic's own QoS, one channel per topic
// (metadata: its QoS kind), the IDL text as the omgidl schema of each type, each payload the
// serialized sample as sent (cdr), log time = arrival (system clock, ns), publish time = the
// writer's source timestamp. A chunk goes to disk at least every second, so a recorder killed
// outright leaves a file readable up to then; a stop drains what the readers already hold
// (acknowledged to their writers) into the capture before closing it. Runs on the thread that
// calls Run().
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
  uint64_t messages() const { return messages_; }

 private:
  struct Impl;
  explicit Recorder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  uint64_t messages_ = 0;
};

}  // namespace clrvis::dds
