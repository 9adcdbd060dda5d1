// Deterministic sample messages of every IDL type, with content that exercises each field
// (large weight vectors, a 30 KB image, nested sequences), for DDS round-trip tests.
#pragma once

#include <cstdint>

#include "idl/clrvis.h"

namespace clrvis::testing {

msg::PolicyWeights SamplePolicyWeights(uint64_t version, size_t params = 300000);
msg::RewardModelWeights SampleRewardModelWeights(uint64_t version);
msg::RolloutChunk SampleRolloutChunk(uint64_t sequence_number);
msg::SampleRequest SampleSampleRequest(uint32_t round);
msg::LabelFrame SampleLabelFrame(uint64_t state_id);
msg::StateMap SampleStateMap(uint32_t round);
msg::ClusterRanking SampleClusterRanking(uint32_t round);
msg::Comparisons SampleComparisons(uint32_t round);
msg::NodeStatus SampleNodeStatus(uint32_t round);

}  // namespace clrvis::testing
