#include "core/dds/status_beacon.h"

#include "core/dds/node_status_msg.h"

namespace clrvis::dds {

std::unique_ptr<StatusBeacon> StatusBeacon::Start(std::unique_ptr<Writer<msg::NodeStatus>> writer,
                                                  NodeReport first, Live live,
                                                  std::chrono::milliseconds period) {
  return std::unique_ptr<StatusBeacon>(
      new StatusBeacon(std::move(writer), std::move(first), std::move(live), period));
}

StatusBeacon::StatusBeacon(std::unique_ptr<Writer<msg::NodeStatus>> writer, NodeReport first,
                           Live live, std::chrono::milliseconds period)
    : writer_(std::move(writer)),
      live_(std::move(live)),
      period_(period),
      report_(std::move(first)),
      thread_([this] { Loop(); }) {}

StatusBeacon::~StatusBeacon() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void StatusBeacon::Update(NodeReport report) {
  std::lock_guard<std::mutex> lock(mutex_);
  report_ = std::move(report);
}

void StatusBeacon::PublishNow() {
  NodeReport r;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    r = report_;
  }
  if (live_) live_(&r);
  (void)writer_->Write(ToMessage(r));
}

void StatusBeacon::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    NodeReport r = report_;
    lock.unlock();
    if (live_) live_(&r);
    (void)writer_->Write(ToMessage(r));
    lock.lock();
    wake_.wait_for(lock, period_, [this] { return stop_; });
  }
}

}  // namespace clrvis::dds
