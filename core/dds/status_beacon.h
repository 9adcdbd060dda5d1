// StatusBeacon: publishes a node's NodeStatus about once a second from a thread of its own, so
// a node whose loop thread is busy for long (the embedder training its encoder, t-SNE) is
// still seen by `clrvis status` and the dashboard. The node's loop thread hands it its latest
// report (Update, cheap: a copy under a mutex); `live` (optional, called on the beacon's
// thread, so it must only read atomics) adds what changes while the loop thread is busy.
// Publishing is best effort (the next one follows in a period).
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "core/dds/endpoint.h"
#include "core/node_report.h"

namespace clrvis::dds {

class StatusBeacon {
 public:
  using Live = std::function<void(NodeReport*)>;
  // publishes with `writer` (the node's, core/dds/role_endpoints.h)
  static std::unique_ptr<StatusBeacon> Start(
      std::unique_ptr<Writer<msg::NodeStatus>> writer, NodeReport first, Live live = {},
      std::chrono::milliseconds period = std::chrono::milliseconds(1000));
  ~StatusBeacon();  // stops the thread (after publishing nothing more)
  StatusBeacon(const StatusBeacon&) = delete;
  StatusBeacon& operator=(const StatusBeacon&) = delete;

  void Update(NodeReport report);
  // Publishes the latest report now (e.g. a last STOPPING one), on the calling thread.
  void PublishNow();

 private:
  StatusBeacon(std::unique_ptr<Writer<msg::NodeStatus>> writer, NodeReport first, Live live,
               std::chrono::milliseconds period);
  void Loop();

  std::unique_ptr<Writer<msg::NodeStatus>> writer_;
  Live live_;
  std::chrono::milliseconds period_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  NodeReport report_;
  bool stop_ = false;
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace clrvis::dds
