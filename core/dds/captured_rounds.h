// The feedback rounds of a topic capture (an MCAP file of `clrvis record`): each round's label
// frames (by state id; the first copy of each), its last StateMap and its last SampleRequest,
// and the reward models the learner published (by version). What tools that study recorded
// rounds read them with (`clrvis human-time`, bench/encoder_budget). A message that does not
// decode is an error naming the file; a capture without a topic gives rounds without it.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "core/dds/topics.h"
#include "core/status.h"

namespace clrvis::dds {

struct CapturedRound {
  uint32_t round = 0;
  std::map<uint64_t, msg::LabelFrame> frames;  // by state id
  std::optional<msg::StateMap> map;
  std::optional<msg::SampleRequest> request;
};

struct CapturedRun {
  std::map<uint32_t, CapturedRound> rounds;                   // every round any message names
  std::map<uint64_t, msg::RewardModelWeights> reward_models;  // by version
};

StatusOr<CapturedRun> ReadCapturedRun(const std::string& path);

}  // namespace clrvis::dds
