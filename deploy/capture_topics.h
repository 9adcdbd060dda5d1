// The topics a capture can hold (every keyless topic of core/dds/topics.h) with what recording
// and replaying need of each: its type's name and largest size, and its QoS kind.
#pragma once

#include <string>
#include <vector>

#include "core/dds/topics.h"

namespace clrvis::cli {

struct CaptureTopic {
  std::string topic, type_name;
  uint32_t max_size = 0;
  dds::TopicKind kind;
};

const std::vector<CaptureTopic>& CaptureTopics();
const CaptureTopic* FindCaptureTopic(const std::string& topic);

}  // namespace clrvis::cli
