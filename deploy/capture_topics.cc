#include "deploy/capture_topics.h"

namespace clrvis::cli {
namespace {

template <typename T>
CaptureTopic Info() {
  typename dds::TopicTraits<T>::PubSubType type;
  return {dds::TopicTraits<T>::kName, type.getName(), type.m_typeSize, dds::TopicTraits<T>::kKind};
}

}  // namespace

const std::vector<CaptureTopic>& CaptureTopics() {
  static const std::vector<CaptureTopic> topics = {
      Info<msg::PolicyWeights>(), Info<msg::RewardModelWeights>(), Info<msg::RolloutChunk>(),
      Info<msg::SampleRequest>(), Info<msg::LabelFrame>(),         Info<msg::StateMap>(),
      Info<msg::ClusterRanking>(), Info<msg::Comparisons>()};
  return topics;
}

const CaptureTopic* FindCaptureTopic(const std::string& topic) {
  for (const CaptureTopic& t : CaptureTopics()) {
    if (t.topic == topic) return &t;
  }
  return nullptr;
}

}  // namespace clrvis::cli
