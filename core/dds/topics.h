// The project's topics: for each message type, its topic name, its generated PubSubType and
// the QoS it travels with (docs/design.md, "Topics and QoS"). This header is the one place
// that says how each topic behaves; writers and readers take their QoS from here.
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <tuple>
#include <utility>

#include "idl/clrvis.h"
#include "idl/clrvisPubSubTypes.h"

namespace clrvis::dds {

enum class TopicKind {
  kLatestState,  // reliable, transient-local, keep-last 1 (readers 8): the newest weights win
  kStream,       // reliable, volatile, keep-all within resource limits: rollout data
  kEvents,       // reliable, transient-local, keep-last 32: requests, maps, rankings
  kFrames,       // reliable, volatile, keep-all: label frames of a round
  kStatus,       // best-effort, volatile, keep-last 1: health and counters
};

template <typename T>
struct TopicTraits;

#define CLRVIS_TOPIC(Type, topic_name, kind)            \
  template <>                                           \
  struct TopicTraits<msg::Type> {                       \
    using PubSubType = msg::Type##PubSubType;           \
    static constexpr const char* kName = topic_name;    \
    static constexpr TopicKind kKind = TopicKind::kind; \
  }

CLRVIS_TOPIC(PolicyWeights, "clrvis/PolicyWeights", kLatestState);
CLRVIS_TOPIC(RewardModelWeights, "clrvis/RewardModelWeights", kLatestState);
CLRVIS_TOPIC(RolloutChunk, "clrvis/RolloutChunk", kStream);
CLRVIS_TOPIC(SampleRequest, "clrvis/SampleRequest", kEvents);
CLRVIS_TOPIC(LabelFrame, "clrvis/LabelFrame", kFrames);
CLRVIS_TOPIC(StateMap, "clrvis/StateMap", kEvents);
CLRVIS_TOPIC(ClusterRanking, "clrvis/ClusterRanking", kEvents);
CLRVIS_TOPIC(Comparisons, "clrvis/Comparisons", kEvents);
CLRVIS_TOPIC(NodeStatus, "clrvis/NodeStatus", kStatus);

#undef CLRVIS_TOPIC

// The one list of the project's message types, in the topics' order (the roles table's, the
// captures' channels'): what goes over every topic iterates over it, so a new type is added
// here and nowhere else by hand.
template <typename... T>
struct MessageList {};
using MessageTypes = MessageList<msg::PolicyWeights, msg::RewardModelWeights, msg::RolloutChunk,
                                 msg::SampleRequest, msg::LabelFrame, msg::StateMap,
                                 msg::ClusterRanking, msg::Comparisons, msg::NodeStatus>;
template <typename T>
struct MessageTag {
  using type = T;
};
// f(MessageTag<T>{}) for every message type T, in the list's order
template <typename F, typename... T>
void ForEachOf(MessageList<T...>, F&& f) {
  (f(MessageTag<T>{}), ...);
}
template <typename F>
void ForEachMessageType(F&& f) {
  ForEachOf(MessageTypes{}, std::forward<F>(f));
}
// std::tuple<H<T>...> over every message type T: one H (a writer, a reader, a relay) of each
template <template <typename> class H, typename List>
struct PerTypeOf;
template <template <typename> class H, typename... T>
struct PerTypeOf<H, MessageList<T...>> {
  using type = std::tuple<H<T>...>;
};
template <template <typename> class H>
using PerMessageType = typename PerTypeOf<H, MessageTypes>::type;
inline constexpr size_t kMessageTypes = std::tuple_size_v<PerMessageType<MessageTag>>;

// Writer / reader QoS of a topic kind. Large samples (weights, frames, chunks) are published
// asynchronously so Fast DDS may fragment them.
eprosima::fastdds::dds::DataWriterQos WriterQos(TopicKind kind);
eprosima::fastdds::dds::DataReaderQos ReaderQos(TopicKind kind);
const char* TopicKindName(TopicKind kind);

}  // namespace clrvis::dds
