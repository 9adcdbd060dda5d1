#include "tests/support/status_watch.h"

#include "core/dds/node_status_msg.h"

namespace clrvis::testing {

StatusWatch::StatusWatch(int domain, const std::string& partition) {
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.partition = partition;
  o.name = "test-watch";
  participant_ = std::move(dds::Participant::Create(o)).value();
  reader_ = std::move(dds::Reader<msg::NodeStatus>::Create(participant_.get())).value();
}

bool StatusWatch::WaitFor(const std::string& node_id,
                          const std::function<bool(const NodeReport&)>& ok,
                          std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (last_.count(node_id) != 0 && ok(last_[node_id])) return true;
  while (std::chrono::steady_clock::now() < deadline) {
    msg::NodeStatus s;
    if (!reader_->TakeWithin(std::chrono::milliseconds(200), &s).ok()) continue;
    NodeReport r = FromMessage(s);
    const std::string id = r.node_id;
    last_[id] = std::move(r);
    if (id == node_id && ok(last_[id])) return true;
  }
  return false;
}

bool StatusWatch::WaitForCounter(const std::string& node_id, const std::string& name,
                                 uint64_t value, std::chrono::seconds timeout) {
  return WaitFor(
      node_id, [&](const NodeReport& r) { return r.Counter(name).value_or(0) >= value; }, timeout);
}

const NodeReport& StatusWatch::last(const std::string& node_id) { return last_[node_id]; }

NodeReport StatusFile(const std::string& path) {
  auto r = ReadReport(path);
  return r.ok() ? *r : NodeReport{};
}

int64_t CounterOf(const NodeReport& report, const std::string& name) {
  const auto value = report.Counter(name);
  return value ? static_cast<int64_t>(*value) : -1;
}

}  // namespace clrvis::testing
