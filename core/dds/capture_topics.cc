#include "core/dds/capture_topics.h"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>

namespace clrvis::dds {
namespace {

template <typename T>
CaptureTopic Info() {
  using PubSubType = typename TopicTraits<T>::PubSubType;
  PubSubType type;
  CaptureTopic t{TopicTraits<T>::kName, type.getName(), type.m_typeSize, TopicTraits<T>::kKind,
                 nullptr};
  if (type.m_isGetKeyDefined) {
    t.key_of = [](const std::vector<uint8_t>& bytes,
                  eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) {
      PubSubType real;
      eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
      std::memcpy(payload.data, bytes.data(), bytes.size());
      payload.length = static_cast<uint32_t>(bytes.size());
      T sample;
      return real.deserialize(&payload, &sample) && real.getKey(&sample, handle, force_md5);
    };
  }
  return t;
}

}  // namespace

const std::vector<CaptureTopic>& CaptureTopics() {
  static const std::vector<CaptureTopic> topics = [] {
    std::vector<CaptureTopic> all;
    ForEachMessageType([&all](auto tag) { all.push_back(Info<typename decltype(tag)::type>()); });
    return all;
  }();
  return topics;
}

const CaptureTopic* FindCaptureTopic(const std::string& topic) {
  for (const CaptureTopic& t : CaptureTopics()) {
    if (t.topic == topic) return &t;
  }
  return nullptr;
}

}  // namespace clrvis::dds
