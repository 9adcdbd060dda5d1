// RoundStates: one feedback round's states as the learner asks for them and receives them:
// the requests of the round (their number and the last one's first state id), the share of
// the states asked of each actor, and the frames received (state vector, oracle reward and
// sender, by state id). An asked actor that goes quiet before sending its share owes the rest:
// MarkQuiet counts it once, and the loop asks the live actors for what is owed by another
// request of the round. Frames are kept by state id, so their arrival order does not matter.
// Not thread-safe.
#pragma once

#include <cstdint>
#include <functional>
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

  // Forgets the round's requests (a new round is asked for); frames that came before its
  // first request (as in a replay) are kept.
  void ClearRequests();
  // Forgets everything (the round is over: its states are in the dataset with the feedback).
  void Clear();

  // A request of `wanted` states split between `actors` (core/sampling.h SampleShare), its
  // ids from `first_id`.
  void Asked(const std::vector<std::string>& actors, int wanted, uint64_t first_id);
  void Add(uint64_t state_id, Frame frame);

  // Asked actors that are not live (by `is_live`) and sent less than their share: what they
  // still owe is added to owed() and their share becomes what they sent. Returns them.
  struct Quiet {
    std::string actor;
    int sent = 0, share = 0;
  };
  std::vector<Quiet> MarkQuiet(const std::function<bool(const std::string&)>& is_live);
  int owed() const { return owed_; }
  // Returns what is owed and counts it as asked for.
  int TakeOwed();

  bool Has(uint64_t state_id) const { return frames_.count(state_id) != 0; }
  size_t size() const { return frames_.size(); }
  const std::map<uint64_t, Frame>& frames() const { return frames_; }
  int requests() const { return requests_; }
  uint64_t last_first_id() const { return last_first_id_; }

 private:
  std::map<uint64_t, Frame> frames_;
  std::map<std::string, int> asked_;  // states asked of each actor in the round
  int owed_ = 0;                      // states lost actors owed that no one was asked for yet
  int requests_ = 0;
  uint64_t last_first_id_ = 0;
};

}  // namespace clrvis
