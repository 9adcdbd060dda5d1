// StateMap: a round's map as it travels from the embedder to the labeler (idl StateMap): the
// round's states by id and their 2-D positions on the t-SNE map, and the reward model the map
// joined. No positions (xy empty): the round's states alone, for a labeler that needs no map
// (DRLHP).
#pragma once

#include <cstdint>
#include <vector>

namespace clrvis {

struct StateMap {
  uint32_t round = 0;
  uint64_t reward_model_version = 0;
  std::vector<uint64_t> state_ids;
  std::vector<float> xy;  // x0 y0 x1 y1 ...: 2 per state, or none

  bool has_positions() const { return xy.size() == 2 * state_ids.size(); }
  // the same map, float for float
  bool operator==(const StateMap& o) const {
    return round == o.round && reward_model_version == o.reward_model_version &&
           state_ids == o.state_ids && xy == o.xy;
  }
};

}  // namespace clrvis
