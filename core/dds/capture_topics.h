// The topics a capture can hold (every topic of core/dds/topics.h) with what recording and
// replaying need of each: its type's name and largest size, its QoS kind, and for a keyed
// topic (NodeStatus) how to find a payload's instance.
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/dds/raw.h"
#include "core/dds/topics.h"
#include "core/status.h"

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

// A captured message's CDR bytes as a sample of its topic's type; bytes that do not decode (a
// short, corrupt or hostile payload) are an error, never an exception.
template <typename T>
StatusOr<T> DecodeCaptured(const std::string& bytes) {
  if (bytes.empty() || bytes.size() > (uint32_t{1} << 30)) {
    return InvalidArgument(std::string(TopicTraits<T>::kName) + ": a captured message of " +
                           std::to_string(bytes.size()) + " bytes");
  }
  typename TopicTraits<T>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  T sample;
  bool ok = false;
  try {
    ok = type.deserialize(&payload, &sample);
  } catch (...) {
    ok = false;
  }
  if (!ok) {
    return InvalidArgument(std::string(TopicTraits<T>::kName) +
                           ": a captured message that does "
                           "not decode");
  }
  return sample;
}

}  // namespace clrvis::dds
