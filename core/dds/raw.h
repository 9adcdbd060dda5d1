// Raw samples: a topic's serialized payload exactly as it travels (the CDR encapsulation header
// and the bytes after it), read and written without decoding. For topic captures: the recorder
// stores what was sent, the replayer sends what was stored. A raw type has the name of the
// project's type for its topic, so it matches that type's writers and readers; a process uses
// either the raw or the decoded type of a topic, never both (the participant keeps the first
// type registered under a name). A keyed topic's raw type is given the function that finds a
// payload's instance (KeyOf: decodes it with the real type and asks that for the key).
#pragma once

#include <cstdint>
#include <cstring>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <functional>
#include <string>
#include <vector>

namespace clrvis::dds {

struct RawSample {
  std::vector<uint8_t> bytes;  // the whole serialized payload
};

// false if the payload does not decode
using KeyOf =
    std::function<bool(const std::vector<uint8_t>& payload,
                       eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5)>;

class RawPubSubType : public eprosima::fastdds::dds::TopicDataType {
 public:
  RawPubSubType(const std::string& type_name, uint32_t max_size, KeyOf key_of = nullptr)
      : key_of_(std::move(key_of)) {
    setName(type_name.c_str());
    m_typeSize = max_size;
    m_isGetKeyDefined = static_cast<bool>(key_of_);
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto* s = static_cast<RawSample*>(data);
    if (s->bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, s->bytes.data(), s->bytes.size());
    payload->length = static_cast<uint32_t>(s->bytes.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto* s = static_cast<RawSample*>(data);
    s->bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto* s = static_cast<RawSample*>(data);
    return [s] { return static_cast<uint32_t>(s->bytes.size()); };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5) override {
    return key_of_ && key_of_(static_cast<RawSample*>(data)->bytes, handle, force_md5);
  }

 private:
  KeyOf key_of_;
};

}  // namespace clrvis::dds
