// Helpers for NodeStatus, the status every node publishes about once a second: building its
// counters and reading one back.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "idl/clrvis.h"

namespace clrvis::dds {

inline msg::Counter MakeCounter(const std::string& name, uint64_t value) {
  msg::Counter c;
  c.name(name);
  c.value(value);
  return c;
}

// The value of the counter `name` in `status`, if it has one.
inline std::optional<uint64_t> CounterValue(const msg::NodeStatus& status,
                                            const std::string& name) {
  for (const auto& c : status.counters()) {
    if (c.name() == name) return c.value();
  }
  return std::nullopt;
}

}  // namespace clrvis::dds
