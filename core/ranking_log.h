// The human labeler's ranking log: every ranking a person submitted on the labeling page, one
// JSON object per line, appended and fdatasync'd before the person is told it was received:
//   {"round":R,"env":"reacher","labeler_id":"human-0","human_seconds":S,"clusters":[[id,...],...],
//    "states":[[id,[x,...]],...]}
// "states" holds the observation of every ranked state as the person saw it, so a record is
// self-contained: a ranking the learner never acknowledged (killed between the page's submit
// and its fit) is restored on resume with exactly the states it ranks, whatever the actors
// sample again (core/state_observations.h). Written by the labeler (RankingLogWriter), read by the
// learner on resume and by `clrvis calibrate` (the seconds real people took). Lines of older logs
// say "iteration" for "round" and may have no states; both are read.
//
// Reading: an unterminated last line (a crash while it was written: never acknowledged) is
// left out; blank lines are skipped; any other line that is not such a record is an error
// naming the file and the line. The writer is thread-safe (the page's HTTP threads).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/durable_lines.h"
#include "core/feedback.h"
#include "core/state_observations.h"
#include "core/status.h"

namespace clrvis {

struct LoggedRanking {
  std::optional<uint32_t> round;  // absent in hand-written logs (calibration only)
  std::string env;                // "" if absent
  std::string labeler_id;
  double human_seconds = 0;                     // > 0
  std::vector<std::vector<uint64_t>> clusters;  // lowest reward first; may be absent (empty)
  StateObservations states;                     // of every clustered state; empty in older logs
  int line = 0;                                 // 1-based, in its file
};

// A ranking of a round from the log, with the states it ranks (empty for older logs).
struct HumanRanking {
  ClusterRanking ranking;
  StateObservations states;
};

// Every record of the log at `path`, in file order. A missing file is NotFound.
StatusOr<std::vector<LoggedRanking>> ReadRankingLog(const std::string& path);

// The rankings of `round` in the log (the records with clusters), in file order.
StatusOr<std::vector<HumanRanking>> LoggedRankingsOf(const std::string& path, uint32_t round);

class RankingLogWriter {
 public:
  // Opens (creates) the log for appending; `env` goes into every record.
  static StatusOr<std::unique_ptr<RankingLogWriter>> Open(const std::string& path,
                                                          const std::string& env);

  // Appends the ranking with the observations of the states it ranks (`states` must hold every
  // one: InvalidArgument, nothing written) and returns once it is on disk (fdatasync). A write
  // or sync error means it is not, and every later Append fails with it (the log may end in a
  // part of a line).
  Status Append(const ClusterRanking& ranking, const StateObservations& states);
  const std::string& path() const { return lines_->path(); }

 private:
  RankingLogWriter(std::unique_ptr<DurableLines> lines, std::string env)
      : lines_(std::move(lines)), env_(std::move(env)) {}
  std::unique_ptr<DurableLines> lines_;  // core/durable_lines.h
  std::string env_;
};

}  // namespace clrvis
