// The topics a capture can hold (every topic of core/dds/topics.h) with what recording and
// replaying need of each: its type's name and largest size, its QoS kind, and for a keyed
// topic (NodeStatus) how to find a payload's instance.
#pragma once

#include <string>
#include <vector>

#include "core/dds/raw.h"
#include "core/dds/topics.h"

namespace clrvis::dds {

struct CaptureTopic {
  std::string topic, type_name;
  uint32_t max_size = 0;
  TopicKind kind;
  KeyOf key_of;  // empty for a keyless topic
  // a new raw type for this topic (the participant takes ownership)
  RawPubSubType* NewRawType() const { return new RawPubSubType(type_name, max_size, key_of); }
};

const std::vector<CaptureTopic>& CaptureTopics();
const CaptureTopic* FindCaptureTopic(const std::string& topic);

}  // namespace clrvis::dds
