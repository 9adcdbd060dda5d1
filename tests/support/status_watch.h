// StatusWatch: a test's window on a live run: a DDS reader of the run's NodeStatus (its domain
// and partition) that waits until a node says what the test waits for, so tests synchronise
// on what nodes report (counters, round, health), never on their log wording.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "core/dds/endpoint.h"
#include "core/node_report.h"

namespace clrvis::testing {

class StatusWatch {
 public:
  StatusWatch(int domain, const std::string& partition);
  // Waits until a status of `node_id` satisfies `ok`; false after `timeout`.
  bool WaitFor(const std::string& node_id, const std::function<bool(const NodeReport&)>& ok,
               std::chrono::seconds timeout);
  // Waits until the node's counter `name` is at least `value`.
  bool WaitForCounter(const std::string& node_id, const std::string& name, uint64_t value,
                      std::chrono::seconds timeout);
  // The last status seen of `node_id` (empty role if none).
  const NodeReport& last(const std::string& node_id);
  // Its participant in the run's domain and partition, for a test's other readers.
  dds::Participant* participant() { return participant_.get(); }

 private:
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Reader<msg::NodeStatus>> reader_;
  std::map<std::string, NodeReport> last_;
};

// The status file a node of a run wrote when it stopped (RUN/logs/NAME.status.json); a
// report with an empty role if there is none.
NodeReport StatusFile(const std::string& path);
// A counter of it, or -1 if it has none (so an assertion shows what was missing).
int64_t CounterOf(const NodeReport& report, const std::string& name);

}  // namespace clrvis::testing
