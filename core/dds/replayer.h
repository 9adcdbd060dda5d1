// Replayer: publishes a capture's messages in log-time order, each on its topic with the
// topic's own QoS and its payload exactly as recorded. It first waits until every replayed
// topic has `wait_readers` matched readers (and `delay_s` more, for the readers to match the
// replay's writers back: a best-effort reader drops what comes from a writer it has not
// matched yet); at `rate` the gaps between log times are kept (divided by the rate); `fast`
// sends without gaps and, at the end, waits until every reliable reader acknowledged
// everything (for tests). start_s / end_s count from the capture's first message, whichever
// topics are replayed. Runs on the thread that calls Run().
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/dds/participant.h"
#include "core/status.h"

namespace clrvis::dds {

struct ReplayOptions {
  ParticipantOptions participant;
  std::string file;
  double rate = 1.0;
  bool fast = false;
  std::vector<std::string> topics;  // empty: every channel of the capture
  double start_s = 0, end_s = -1;   // end_s < 0: to the end
  int wait_readers = 1;
  double wait_timeout_s = 60;
  double delay_s = 0.5;
};

class Replayer {
 public:
  // Opens the capture and makes a writer per replayed channel; a channel that is not a topic of
  // this project, or no channel to replay, is an error.
  static StatusOr<std::unique_ptr<Replayer>> Open(const ReplayOptions& options);
  ~Replayer();
  // Until every message is sent or *stop turns true.
  Status Run(const std::atomic<bool>* stop);
  uint64_t sent() const { return sent_; }
  // Empty for a whole capture; else why it was cut short (what it holds is replayed).
  const std::string& truncation() const;

 private:
  struct Impl;
  explicit Replayer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  uint64_t sent_ = 0;
};

}  // namespace clrvis::dds
