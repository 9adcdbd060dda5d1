// RoundStates: one feedback round's states as the learner asks for them and receives them. The
// round's states come from its sample slots (core/sampling.h): slot k gives SampleShare(wanted,
// slots, k) states with the ids StateId(round, k, j). It keeps the frames received (state vector,
// oracle reward, sender) by state id, so their arrival order does not matter and a state sent twice
// counts once. Who holds which slot is the round's WorkLedger's (learner/feedback_round.h). Not
// thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace clrvis {

class RoundStates {
 public:
  struct Frame {
    std::vector<float> state;
    double oracle_reward = 0;  // for the logs (the reward model's agreement), never trained on
    std::string actor;         // who sent it
  };

  // A new round of `wanted` states from `slots` sample slots: nothing asked yet. Frames of the
  // same round that came before (as in a replay) are kept.
  void Begin(uint32_t round, int slots, int wanted);
  // Forgets everything (the round is over: its states are in the dataset with the feedback).
  void Clear();

  int slots() const { return static_cast<int>(share_.size()); }
  int share(uint32_t slot) const { return share_[slot]; }
  int received(uint32_t slot) const { return received_[slot]; }
  bool complete(uint32_t slot) const { return received_[slot] >= share_[slot]; }
  // every slot has all of its states
  bool AllComplete() const;

  // Takes a frame if its id is one of the round's states; false (and nothing kept) if not.
  bool Add(uint64_t state_id, Frame frame);

  bool Has(uint64_t state_id) const { return frames_.count(state_id) != 0; }
  size_t size() const { return frames_.size(); }
  const std::map<uint64_t, Frame>& frames() const { return frames_; }
  // the requests made of the round so far
  int requests() const { return requests_; }
  void CountRequest() { ++requests_; }

 private:
  uint32_t round_ = 0;
  int wanted_ = 0;
  std::map<uint64_t, Frame> frames_;
  std::vector<int> share_, received_;
  int requests_ = 0;
};

}  // namespace clrvis
