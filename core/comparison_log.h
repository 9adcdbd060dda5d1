// The comparison log: every answer a person gave on the comparison page (DRLHP with a person:
// labeler/compare_server.h), one JSON object a line, appended and fdatasync'd before the page
// is told it was received (core/durable_lines.h):
//   {"round":R,"env":"reacher","labeler_id":"human-0","index":I,"first":A,"second":B,
//    "choice":"left","seconds":S,"states":[[A,[x,...]],[B,[x,...]]]}
// index: the pair's place among the round's pairs; choice: left (the first state is better),
// right, equal or skip; seconds: from the pair's display to the answer. With the observations
// of both states a record is self-contained (core/state_observations.h). A restarted labeler
// reads the round's answers back and asks only the rest; the round's ComparisonSet is made of
// them (ComparisonsOf).
//
// Reading: an unterminated last line is left out (never acknowledged), blank lines are
// skipped, and any other line that is not such a record is an error naming the file and line.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/durable_lines.h"
#include "core/feedback.h"
#include "core/state_observations.h"
#include "core/status.h"

namespace clrvis {

enum class PairChoice { kLeft, kRight, kEqual, kSkip };
const char* PairChoiceName(PairChoice choice);  // "left", "right", "equal", "skip"
StatusOr<PairChoice> PairChoiceOf(const std::string& name);

struct PairAnswer {
  uint32_t round = 0;
  int index = 0;  // the pair's place among the round's
  uint64_t first = 0, second = 0;
  PairChoice choice = PairChoice::kSkip;
  double seconds = 0;        // > 0
  StateObservations states;  // of first and second
  int line = 0;              // 1-based, in its file (when read)
  std::string env;           // the log's environment, "" if absent (when read; Append writes
                             // its writer's)
};

// Every record of the log, in file order; a missing file is NotFound.
StatusOr<std::vector<PairAnswer>> ReadComparisonLog(const std::string& path);
// The answers of `round`, in file order.
StatusOr<std::vector<PairAnswer>> LoggedAnswersOf(const std::string& path, uint32_t round);

// The round's comparisons from its answers: left -> preference 1 (first over second), right 0,
// equal 0.5, skip left out; the human seconds are every answer's, a skipped pair's too (the
// person spent them).
ComparisonSet ComparisonsOf(uint32_t round, const std::string& labeler_id,
                            const std::vector<PairAnswer>& answers);

class ComparisonLogWriter {
 public:
  static StatusOr<std::unique_ptr<ComparisonLogWriter>> Open(const std::string& path,
                                                             const std::string& env);
  // Appends the answer with both states' observations (missing ones: InvalidArgument, nothing
  // written) and returns once it is on disk; a failed write fails every later one.
  Status Append(const std::string& labeler_id, const PairAnswer& answer);
  const std::string& path() const { return lines_->path(); }

 private:
  ComparisonLogWriter(std::unique_ptr<DurableLines> lines, std::string env)
      : lines_(std::move(lines)), env_(std::move(env)) {}
  std::unique_ptr<DurableLines> lines_;
  std::string env_;
};

}  // namespace clrvis
