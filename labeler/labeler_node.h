// LabelerNode: the labeler process: a LabelerLoop (labeler/labeler_loop.h: frames and maps in,
// feedback out, what it says of itself) wired to DDS and, for a person, to the web page
// (labeler/human_server.h). All DDS work on the thread that calls Run().
//
// - Frames come through the frame gate (core/frame_gate.h: an actor's frames of the slots the
//   learner dealt it, under the certificate the learner holds its id bound to); maps from the
//   embedder; the loop's rankings and comparisons go out on their writers.
// - A person's ranking (submitted on an HTTP thread) is appended with the observations of the
//   states it ranks to labeler.human.log_file (core/ranking_log.h: on disk before the person is
//   told it was received, so a ranking a person gave is never lost, even if the learner never
//   got it), then published. One that cannot be logged stops the node with the reason. A person
//   comparing (labeler.human.task: compare) answers the round's pairs on the comparison page;
//   each answer is logged first (labeler/person_comparisons.h) and the round's comparisons are
//   published once its last pair is answered.
// - Its NodeStatus (core/dds/status_beacon.h) is the loop's report with the gate's and the
//   participant's counters and the peer watch's wait.
// - Discovery that recovers (core/dds/peer_watch.h): a role not met within
//   dds.discovery_deadline_s has the simulated kinds make a new participant (a few times, with
//   a back-off) keeping everything the loop holds, and publishing its last answer again; a
//   person's page keeps its participant and shows the wait.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>

#include "core/clock.h"
#include "core/dds/endpoint.h"
#include "core/dds/gated_frames.h"
#include "core/dds/peer_watch.h"
#include "core/dds/status_beacon.h"
#include "core/dds/take_loop.h"
#include "core/node_report.h"
#include "core/ranking_log.h"
#include "labeler/human_server.h"
#include "labeler/labeler_loop.h"
#include "labeler/person_comparisons.h"

namespace clrvis {

struct LabelerNodeOptions : LabelerLoopOptions {
  dds::ParticipantOptions dds;
  std::string token;  // the page's (human kind); empty: the config's, else a new one
};

class LabelerNode : private LabelerOutputs {
 public:
  static StatusOr<std::unique_ptr<LabelerNode>> Create(const LabelerNodeOptions& options);
  ~LabelerNode() override;
  Status Run(const std::atomic<bool>* stop_flag);
  int answered() const { return loop_->answered(); }
  NodeReport Report() const;
  // the web page's address with its token (human kind), empty otherwise: for a terminal only
  std::string url() const {
    return server_ ? server_->Url() : compare_server_ ? compare_server_->Url() : std::string();
  }

 private:
  explicit LabelerNode(const LabelerNodeOptions& options) : options_(options) {}
  // The participant, its endpoints, the take loop and the status beacon, made (again: the
  // participant's `restarts`-th; the loop's last answer is published again).
  Status Connect(int restarts);
  void Tick();
  Status SendRanking(const ClusterRanking& ranking) override;
  Status SendComparisons(const ComparisonSet& set) override;
  Status ShowToPerson(uint32_t round, std::vector<HumanMapState> states) override;
  Status ShowPairsToPerson(uint32_t round, std::vector<std::pair<uint64_t, uint64_t>> pairs,
                           std::unordered_map<uint64_t, ComparedState> states) override;
  Status PublishHumanRanking(const ClusterRanking& ranking, const StateObservations& states);
  // a person's answer on the comparison page (an HTTP thread): logged, and the round's
  // comparisons published once its last pair is answered
  Status TakeHumanAnswer(const PairAnswer& answer);
  Status PublishPersonsComparisons(const ComparisonSet& set);
  int page_port() const {
    return server_ ? server_->port() : compare_server_ ? compare_server_->port() : 0;
  }

  LabelerNodeOptions options_;
  SteadyClock clock_;
  std::unique_ptr<LabelerLoop> loop_;
  std::unique_ptr<dds::Participant> participant_;
  // the learner, embedder and actors met in time; it may stall the node only while it has
  // answered nothing and holds no map (and never a person's page: it stays where it is)
  std::unique_ptr<dds::PeerWatch> peers_;
  std::unique_ptr<dds::Reader<msg::LabelFrame>> frames_;
  std::unique_ptr<dds::Reader<msg::SampleRequest>> requests_;  // the deals (core/frame_gate.h)
  FrameGate<msg::LabelFrame> gate_;                            // kept across participants
  std::unique_ptr<dds::Reader<msg::StateMap>> maps_;
  std::unique_ptr<dds::Reader<msg::RewardModelWeights>> reward_weights_;
  std::unique_ptr<dds::Writer<msg::ClusterRanking>> rankings_;
  std::unique_ptr<dds::Writer<msg::Comparisons>> comparisons_;
  std::unique_ptr<dds::TakeLoop> take_;
  Status stalled_;  // this participant's discovery stalled: Run() makes a new one
  // a person's ranking that could not be logged (set on an HTTP thread): the labeler stops
  std::mutex log_failure_mutex_;
  Status log_failure_;
  // the last round a person ranked, and the rankings logged (set on an HTTP thread)
  std::atomic<int64_t> ranked_round_{-1};
  std::atomic<uint64_t> rankings_logged_{0};
  std::unique_ptr<RankingLogWriter> ranking_log_;          // the human kind, ranking
  std::unique_ptr<PersonComparisons> person_comparisons_;  // the human kind, comparing
  std::unique_ptr<dds::StatusBeacon> beacon_;
  // last: destroyed first, so no HTTP thread can reach the log or the writers after them
  std::unique_ptr<HumanLabelServer> server_;
  std::unique_ptr<HumanCompareServer> compare_server_;
};

}  // namespace clrvis
