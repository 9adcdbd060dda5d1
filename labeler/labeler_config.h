// LabelerConfig: the `labeler` section of a run config: which labeler (the paper's simulated
// CLRVis human, the DRLHP oracle baseline, or a person on the labeling page) and its settings.
#pragma once

#include <string>

#include "labeler/drlhp.h"
#include "labeler/simulated_human.h"

namespace clrvis {

// How DRLHP's comparisons are spread over the rounds.
enum class DrlhpMode { kEqualTime, kSchedule };
// how DRLHP picks the pairs it asks about: uniformly among the round's states (the paper's
// baseline), or by the disagreement of the learner's reward ensemble (Christiano et al. 2017)
enum class QuerySelection { kUniform, kDisagreement };
// Who labels: the paper's simulated CLRVis human, the DRLHP oracle baseline, or a real person.
enum class LabelerKind { kSimulated, kDrlhp, kHuman };
const char* LabelerKindName(LabelerKind kind);  // "simulated", "drlhp", "human"

struct DrlhpLabelerConfig {
  double seconds_per_comparison = 3.0;  // paper: the lower bound of Christiano et al.
  // "equal_time": each round gets floor(clrvis_seconds_per_round / 3) comparisons (the
  // paper's short-term figure); "schedule": `total` over `rounds` rounds, 25% first, then
  // hyperbolic (labeler/drlhp.h)
  DrlhpMode mode = DrlhpMode::kEqualTime;
  double clrvis_seconds_per_round = 45.0;  // = simulated_human.seconds_per_ranking
  DrlhpScheduleConfig schedule;
  TeacherConfig teacher;
  // "disagreement": from `candidates` x the round's count of uniformly drawn pairs, the most
  // disputed by the reward model's members (labeler/drlhp.h; needs reward_model.ensemble >= 2)
  QuerySelection query_selection = QuerySelection::kUniform;
  int candidates = 10;
  Status Validate(const std::string& file) const;
};
void ReadFields(YamlFields* fields, DrlhpLabelerConfig* out);

// A real person through the web page: ranking clusters of the map (labeler/human_server.h), or,
// for DRLHP with a person, comparing pairs of states (labeler/compare_server.h: the pairs as
// labeler.drlhp picks them, its count and query selection)
enum class HumanTask { kRank, kCompare };
struct HumanLabelerConfig {
  HumanTask task = HumanTask::kRank;
  std::string host = "127.0.0.1";  // loopback only unless set otherwise (and allow_remote)
  bool allow_remote = false;       // a host other machines can reach: plaintext HTTP, on purpose
  int port = 8765;                 // 0: any free port
  // empty: a new one per session (256 random bits), shown on the terminal only; a set one has
  // at least 32 characters and is never copied into the run folder
  std::string token;
  // every accepted ranking (or answer), fsync'd first; empty: human_rankings.jsonl, or
  // human_comparisons.jsonl for the compare task
  std::string log_file;
  std::string LogFile() const {
    if (!log_file.empty()) return log_file;
    return task == HumanTask::kCompare ? "human_comparisons.jsonl" : "human_rankings.jsonl";
  }
  Status Validate(const std::string& file) const;
};
void ReadFields(YamlFields* fields, HumanLabelerConfig* out);

struct LabelerConfig {
  LabelerKind kind = LabelerKind::kSimulated;  // simulated | drlhp | human
  SimulatedHumanConfig simulated_human;
  DrlhpLabelerConfig drlhp;
  HumanLabelerConfig human;
  double frame_timeout_s = 30.0;  // wait this long for the frames a map names, then go on
  Status Validate(const std::string& file) const;
  // DRLHP's pairs: its own labeler's, or a person comparing them
  bool compares() const {
    return kind == LabelerKind::kDrlhp ||
           (kind == LabelerKind::kHuman && human.task == HumanTask::kCompare);
  }
};
void ReadFields(YamlFields* fields, LabelerConfig* out);

}  // namespace clrvis
