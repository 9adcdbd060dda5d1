// LabelerNode: the labeler process. Keeps the oracle reward of every
// LabelFrame of the current rounds (the simulated labelers may see it; nothing else does), and
// on each round's StateMap publishes feedback: the simulated CLRVis human's ClusterRanking, or
// DRLHP's Comparisons, with the human seconds charged; for a real person ("human") it shows
// the map on the web page (labeler/human_server.h) and publishes the ranking submitted there,
// after appending it with the observations of the states it ranks to labeler.human.log_file
// (core/ranking_log.h: on disk before the person is told it was received, so a ranking a person
// gave is never lost, even if the learner never got it). A frame whose state is not the env's
// size or not finite is counted and never applied. One answer per round: a
// repeated or older map is dropped. A map naming states whose frames have not arrived waits for
// them up to labeler.frame_timeout_s, then goes on with the states it knows (and says so). All work
// on the thread that calls Run(). Its NodeStatus (core/dds/status_beacon.h) says what it does
// (waiting for a map, for a map's frames, for a person since when) and turns DEGRADED, with
// the reason, while a map waits for its frames over 5 s, after a round labelled without some of
// its frames (until a whole one), and when a round could not be labelled.
//
// Discovery that recovers (core/dds/peer_watch.h): a role not met within
// dds.discovery_deadline_s has the simulated kinds make a new participant (a few times, with a
// back-off) keeping everything the node holds — the frames, the pending map, its last answer,
// which it publishes again; a person's page keeps its participant and shows the wait.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>

#include "core/clock.h"
#include "core/dds/endpoint.h"
#include "core/dds/gated_frames.h"
#include "core/dds/peer_watch.h"
#include "core/dds/status_beacon.h"
#include "core/dds/take_loop.h"
#include "core/node_report.h"
#include "core/ranking_log.h"
#include "labeler/human_server.h"
#include "labeler/labeler_config.h"

namespace clrvis {

struct LabelerNodeOptions {
  LabelerConfig config;
  dds::ParticipantOptions dds;
  uint64_t seed = 0;
  std::string labeler_id = "labeler-0";
  std::string env;    // the run's environment; written with each human ranking (for calibrate)
  std::string token;  // the page's (human kind); empty: the config's, else a new one
};

class LabelerNode {
 public:
  static StatusOr<std::unique_ptr<LabelerNode>> Create(const LabelerNodeOptions& options);
  ~LabelerNode();
  Status Run(const std::atomic<bool>* stop_flag);
  int answered() const { return answered_; }
  // role labeler; counters: maps answered, rankings and comparison sets published
  NodeReport Report() const;
  // the web page's address with its token (human kind), empty otherwise: for a terminal only
  std::string url() const { return server_ ? server_->Url() : std::string(); }

 private:
  explicit LabelerNode(const LabelerNodeOptions& options);
  // The participant, its endpoints, the take loop and the status beacon, made (again: the
  // participant's `restarts`-th; its last answer is published again).
  Status Connect(int restarts);
  void OnFrame(const msg::LabelFrame& frame);
  void OnMap(const msg::StateMap& map);
  void MaybeAnswer();  // Label, then the status
  void Label();
  Status Answer(const msg::StateMap& map);
  Status ShowToHuman(const msg::StateMap& map);
  Status PublishHumanRanking(const ClusterRanking& ranking, const StateObservations& states);

  LabelerNodeOptions options_;
  SteadyClock clock_;
  std::unique_ptr<dds::Participant> participant_;
  // the learner, embedder and actors met in time; it may stall the node only while it has
  // answered nothing and holds no map (and never a person's page: it stays where it is)
  std::unique_ptr<dds::PeerWatch> peers_;
  std::unique_ptr<dds::Reader<msg::LabelFrame>> frames_;
  std::unique_ptr<dds::Reader<msg::SampleRequest>> requests_;  // the deals (core/frame_gate.h)
  FrameGate<msg::LabelFrame> gate_;                            // kept across participants
  std::unique_ptr<dds::Reader<msg::StateMap>> maps_;
  std::unique_ptr<dds::Writer<msg::ClusterRanking>> rankings_;
  std::unique_ptr<dds::Writer<msg::Comparisons>> comparisons_;
  std::unique_ptr<dds::TakeLoop> loop_;
  struct Known {
    uint32_t round;
    double oracle;             // for the simulated labelers only
    std::vector<uint8_t> png;  // for the human kind only
    std::vector<float> state;  // for the human kind only (logged with a ranking)
  };
  std::map<uint64_t, Known> known_;  // state id -> what the round's frame said
  std::unique_ptr<msg::StateMap> pending_;
  std::chrono::steady_clock::time_point pending_since_;
  int64_t last_round_ = -1;
  Status failure_;  // a round that could not be answered: the run cannot go on without it
  Status stalled_;  // this participant's discovery stalled: Run() makes a new one
  std::optional<msg::ClusterRanking> last_ranking_;  // the simulated kinds' last answer
  std::optional<msg::Comparisons> last_comparisons_;
  // a person's ranking that could not be logged (set on an HTTP thread): the labeler stops
  std::mutex log_failure_mutex_;
  Status log_failure_;
  int answered_ = 0;
  std::string degraded_;  // the last round was labelled without some of its frames
  // the human kind: the round on the page since when, and the last one a person ranked (set
  // on an HTTP thread)
  int64_t shown_round_ = -1;
  std::chrono::system_clock::time_point shown_since_;
  std::atomic<int64_t> ranked_round_{-1};
  std::atomic<uint64_t> rankings_logged_{0};
  uint64_t malformed_maps_ = 0;    // no states, or positions that do not match them
  uint64_t malformed_frames_ = 0;  // a state of the wrong size, or values that are not finite
  size_t obs_dim_ = 0;             // the env's; 0 if the env is not known (not checked)
  std::vector<int64_t> schedule_;
  std::unique_ptr<RankingLogWriter> ranking_log_;  // the human kind only
  std::unique_ptr<dds::StatusBeacon> beacon_;
  // last: destroyed first, so no HTTP thread can reach the log or the writers after them
  std::unique_ptr<HumanLabelServer> server_;
};

}  // namespace clrvis
