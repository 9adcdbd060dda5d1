// PersonComparisons: a person's DRLHP comparisons, round by round, as the labeler node keeps
// them (labeler.kind: human, labeler.human.task: compare). Each answer the comparison page takes
// (labeler/compare_server.h) is appended to the comparison log, durably, before anything else
// (core/comparison_log.h) and kept; once every pair of the round is answered, the round's
// ComparisonSet is made of its answers (those of the log and those taken since) and handed back
// to be published, without reading the log again on the page's thread. A round shown again (a
// restarted labeler) starts from the log: the pairs answered before stay answered, and a round
// already answered in full is complete at once. The log's answers must be for the pairs shown
// (the pairs come from the round's own stream, so they are); other ones are an error. Thread-safe:
// the page's HTTP threads and the node's thread.
#pragma once

#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/comparison_log.h"
#include "core/feedback.h"

namespace clrvis {

class PersonComparisons {
 public:
  static StatusOr<std::unique_ptr<PersonComparisons>> Open(const std::string& log_path,
                                                           const std::string& env,
                                                           const std::string& labeler_id);

  struct Shown {
    std::set<int> answered;                 // the pairs answered before
    std::optional<ComparisonSet> complete;  // every pair answered before: the round's set
  };
  // The round's pairs are on the page now.
  StatusOr<Shown> Show(uint32_t round, const std::vector<std::pair<uint64_t, uint64_t>>& pairs);
  // A valid answer of the page: logged; the round's set once it was the last pair unanswered.
  StatusOr<std::optional<ComparisonSet>> Take(const PairAnswer& answer);

  uint64_t answers_logged() const;
  int64_t completed_round() const;  // the last round whose set was made, -1: none

 private:
  PersonComparisons(std::unique_ptr<ComparisonLogWriter> log, std::string labeler_id)
      : log_(std::move(log)), labeler_id_(std::move(labeler_id)) {}
  std::unique_ptr<ComparisonLogWriter> log_;
  std::string labeler_id_;
  mutable std::mutex mutex_;
  uint32_t round_ = 0;
  bool showing_ = false;
  std::vector<std::pair<uint64_t, uint64_t>> pairs_;
  std::vector<PairAnswer> answers_;  // the round's, as logged (from the log, then taken)
  uint64_t logged_ = 0;
  int64_t completed_ = -1;
};

}  // namespace clrvis
