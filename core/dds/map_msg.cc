#include "core/dds/map_msg.h"

namespace clrvis {

msg::StateMap ToMessage(const StateMap& map) {
  msg::StateMap m;
  m.round(map.round);
  m.reward_model_version(map.reward_model_version);
  m.state_ids(map.state_ids);
  m.xy(map.xy);
  return m;
}

StateMap FromMessage(const msg::StateMap& m) {
  StateMap map;
  map.round = m.round();
  map.reward_model_version = m.reward_model_version();
  map.state_ids = m.state_ids();
  map.xy = m.xy();
  return map;
}

}  // namespace clrvis
