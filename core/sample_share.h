// How a SampleRequest's states_wanted is split between its actor_ids: the actor at `position`
// in a list of `actors` samples this many (the first wanted % actors take one more), so no
// state is sampled twice. The actors and the learner (which asks the live actors for what a
// lost one owed) must agree on it.
#pragma once

namespace clrvis {

inline int SampleShare(int wanted, int actors, int position) {
  return wanted / actors + (position < wanted % actors ? 1 : 0);
}

}  // namespace clrvis
