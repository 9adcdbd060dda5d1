#include "core/dds/node_status_msg.h"

namespace clrvis {
namespace {

msg::Health ToHealth(Health h) {
  switch (h) {
    case Health::kStarting:
      return msg::Health::HEALTH_STARTING;
    case Health::kOk:
      return msg::Health::HEALTH_OK;
    case Health::kDegraded:
      return msg::Health::HEALTH_DEGRADED;
    case Health::kStopping:
      return msg::Health::HEALTH_STOPPING;
  }
  return msg::Health::HEALTH_OK;
}

Health FromHealth(msg::Health h) {
  switch (h) {
    case msg::Health::HEALTH_STARTING:
      return Health::kStarting;
    case msg::Health::HEALTH_OK:
      return Health::kOk;
    case msg::Health::HEALTH_DEGRADED:
      return Health::kDegraded;
    case msg::Health::HEALTH_STOPPING:
      return Health::kStopping;
  }
  return Health::kDegraded;  // a value this build does not know
}

}  // namespace

msg::NodeStatus ToMessage(const NodeReport& r) {
  msg::NodeStatus m;
  m.role(r.role);
  m.node_id(r.node_id);
  m.round(r.round);
  m.health(ToHealth(r.health));
  m.detail(r.detail);
  for (const auto& [name, value] : r.counters) {
    msg::Counter c;
    c.name(name);
    c.value(value);
    m.counters().push_back(c);
  }
  return m;
}

NodeReport FromMessage(const msg::NodeStatus& m) {
  NodeReport r;
  r.role = m.role();
  r.node_id = m.node_id();
  r.round = m.round();
  r.health = FromHealth(m.health());
  r.detail = m.detail();
  for (const auto& c : m.counters()) r.Add(c.name(), c.value());
  return r;
}

}  // namespace clrvis
