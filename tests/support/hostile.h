// A stranger on a run's domain and partition, as issue 20 found one could be: well-formed
// samples only, each one meant to take the run over if it were accepted: policy and reward
// weights of the last version there can be, a sample request and a map of a round far ahead,
// the learner's "stopping" status, a fake actor's status, rankings and comparisons of the
// first rounds, label frames of the first rounds' state ids. It makes every writer its
// participant may have (all of them without security or as another CA's replayer).
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <vector>

#include "core/child_process.h"
#include "core/dds/endpoint.h"

namespace clrvis::testing {

class HostileStranger {
 public:
  // a participant with `options` (their partition, domain and security as the test chose)
  static std::unique_ptr<HostileStranger> Create(const dds::ParticipantOptions& options);
  ~HostileStranger();

  // One of each hostile sample.
  void Publish();
  // From now on its label frames pass every check of their form for a run of this
  // observation size and image size (a state of `obs_dim` finite values, a decodable PNG of
  // image_size x image_size): only who sent them can tell them from a real actor's.
  void MakeFramesWellFormed(int obs_dim, int image_size);
  // The most readers any of its writers has matched so far (checked at each Publish).
  int max_matched() const { return max_matched_; }
  int published() const { return published_; }
  // how many of its 8 writers it could make (all of them without security; under it, those its
  // permissions grant in its partition)
  int writers_made() const { return writers_made_; }

 private:
  HostileStranger() = default;
  struct Writers;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<Writers> writers_;
  int max_matched_ = 0;
  int published_ = 0;
  int writers_made_ = 0;
  int obs_dim_ = 0, image_size_ = 0;  // 0: the frames of tests/support/samples.h
  std::vector<uint8_t> png_;
};

// Every stranger publishes once each 100 ms until `run` exits (its exit code) or `limit` passes
// (nullopt).
std::optional<int> PublishUntilExit(const std::vector<std::unique_ptr<HostileStranger>>& strangers,
                                    ChildProcess* run, std::chrono::seconds limit);

}  // namespace clrvis::testing
