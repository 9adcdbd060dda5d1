#include "core/dds/topics.h"

namespace clrvis::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

// keep-all topics hold at most this many unacknowledged samples per writer; a writer that
// gets this far ahead of its slowest reader blocks in Write() for up to kMaxBlocking.
constexpr int32_t kStreamMaxSamples = 4096;
constexpr int32_t kEventsDepth = 32;
constexpr int32_t kLatestStateReaderDepth = 8;
// NodeStatus is keyed by node id, one sample each: room for every node a reader may hear
// (Fast DDS's default of 10 instances would drop the statuses of a run's eighth actor on)
constexpr int32_t kStatusInstances = 4096;
const eprosima::fastrtps::Duration_t kMaxBlocking{5, 0};

struct Policies {
  fdds::ReliabilityQosPolicyKind reliability;
  fdds::DurabilityQosPolicyKind durability;
  fdds::HistoryQosPolicyKind history;
  int32_t depth;
  bool asynchronous;
};

Policies PoliciesOf(TopicKind kind) {
  switch (kind) {
    case TopicKind::kLatestState:
      return {fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS,
              fdds::KEEP_LAST_HISTORY_QOS, 1, true};
    case TopicKind::kStream:
      return {fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS,
              fdds::KEEP_ALL_HISTORY_QOS, kStreamMaxSamples, true};
    case TopicKind::kEvents:
      return {fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS,
              fdds::KEEP_LAST_HISTORY_QOS, kEventsDepth, true};
    case TopicKind::kFrames:  // 30 KB frames fit one message of either transport: synchronous
      return {fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS,
              fdds::KEEP_ALL_HISTORY_QOS, kStreamMaxSamples, false};
    case TopicKind::kStatus:
      return {fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS,
              fdds::KEEP_LAST_HISTORY_QOS, 1, false};
  }
  return {fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS,
          fdds::KEEP_LAST_HISTORY_QOS, 1, false};
}

template <typename Qos>
void ApplyCommon(TopicKind kind, const Policies& p, Qos* qos) {
  qos->reliability().kind = p.reliability;
  qos->durability().kind = p.durability;
  qos->history().kind = p.history;
  qos->history().depth = p.depth;
  if (p.history == fdds::KEEP_ALL_HISTORY_QOS) {
    qos->resource_limits().max_samples = p.depth;
    qos->resource_limits().max_instances = 1;
    qos->resource_limits().max_samples_per_instance = p.depth;
  }
  if (kind == TopicKind::kStatus) {
    qos->resource_limits().max_instances = kStatusInstances;
    qos->resource_limits().max_samples = kStatusInstances * p.depth;
    qos->resource_limits().max_samples_per_instance = p.depth;
  }
  // unbounded sequences: payloads are sized per sample, never by the type's maximum
  qos->endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

}  // namespace

fdds::DataWriterQos WriterQos(TopicKind kind) {
  const Policies p = PoliciesOf(kind);
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  ApplyCommon(kind, p, &qos);
  qos.reliability().max_blocking_time = kMaxBlocking;
  // heartbeats every 100 ms instead of Fast DDS's 3 s: a keep-all writer whose history is
  // full waits for acknowledgements, which readers send in answer to heartbeats
  qos.reliable_writer_qos().times.heartbeatPeriod.seconds = 0;
  qos.reliable_writer_qos().times.heartbeatPeriod.nanosec = 100000000;
  qos.publish_mode().kind =
      p.asynchronous ? fdds::ASYNCHRONOUS_PUBLISH_MODE : fdds::SYNCHRONOUS_PUBLISH_MODE;
  // data sharing would put every sample in a per-writer /dev/shm segment; the SHM transport
  // of the profile already carries samples between local processes
  qos.data_sharing().off();
  return qos;
}

fdds::DataReaderQos ReaderQos(TopicKind kind) {
  const Policies p = PoliciesOf(kind);
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  ApplyCommon(kind, p, &qos);
  if (kind == TopicKind::kLatestState) {
    // samples from writers not of the run (a stranger, another run) are dropped only when
    // taken (Participant::Accepts): with room for one, a burst of them arriving before the loop
    // takes the run's own (the reward model a round waits for) would push it out for good
    qos.history().depth = kLatestStateReaderDepth;
  }
  qos.data_sharing().off();
  return qos;
}

const char* TopicKindName(TopicKind kind) {
  switch (kind) {
    case TopicKind::kLatestState:
      return "latest-state";
    case TopicKind::kStream:
      return "stream";
    case TopicKind::kEvents:
      return "events";
    case TopicKind::kFrames:
      return "frames";
    case TopicKind::kStatus:
      return "status";
  }
  return "unknown";
}

}  // namespace clrvis::dds
