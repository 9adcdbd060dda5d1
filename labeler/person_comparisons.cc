#include "labeler/person_comparisons.h"

#include "core/files.h"

namespace clrvis {

StatusOr<std::unique_ptr<PersonComparisons>> PersonComparisons::Open(
    const std::string& log_path, const std::string& env, const std::string& labeler_id) {
  CLRVIS_ASSIGN_OR_RETURN(std::unique_ptr<ComparisonLogWriter> log,
                          ComparisonLogWriter::Open(log_path, env));
  return std::unique_ptr<PersonComparisons>(new PersonComparisons(std::move(log), labeler_id));
}

StatusOr<PersonComparisons::Shown> PersonComparisons::Show(
    uint32_t round, const std::vector<std::pair<uint64_t, uint64_t>>& pairs) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<PairAnswer> before;
  if (PathExists(log_->path())) {
    CLRVIS_ASSIGN_OR_RETURN(before, LoggedAnswersOf(log_->path(), round));
  }
  Shown shown;
  answers_.clear();
  for (const PairAnswer& a : before) {
    if (a.index < 0 || static_cast<size_t>(a.index) >= pairs.size() ||
        pairs[static_cast<size_t>(a.index)] != std::make_pair(a.first, a.second)) {
      return FailedPrecondition(log_->path() + ":" + std::to_string(a.line) + ": round " +
                                std::to_string(round) + "'s logged answer to pair " +
                                std::to_string(a.index) +
                                " is not of the pair shown now (another run's log?)");
    }
    // one answer a pair: the first the log holds (the page never takes a pair twice)
    if (shown.answered.insert(a.index).second) answers_.push_back(a);
  }
  round_ = round;
  showing_ = true;
  pairs_ = pairs;
  if (shown.answered.size() == pairs_.size()) {
    completed_ = round;
    shown.complete = ComparisonsOf(round_, labeler_id_, answers_);
  }
  return shown;
}

StatusOr<std::optional<ComparisonSet>> PersonComparisons::Take(const PairAnswer& answer) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!showing_ || answer.round != round_ || answer.index < 0 ||
      static_cast<size_t>(answer.index) >= pairs_.size() ||
      pairs_[static_cast<size_t>(answer.index)] != std::make_pair(answer.first, answer.second)) {
    return FailedPrecondition("an answer to pair " + std::to_string(answer.index) + " of round " +
                              std::to_string(answer.round) + ", which is not on the page");
  }
  for (const PairAnswer& a : answers_) {
    if (a.index == answer.index) {
      return FailedPrecondition("pair " + std::to_string(answer.index) + " is already answered");
    }
  }
  CLRVIS_RETURN_IF_ERROR(log_->Append(labeler_id_, answer));  // durable before anything else
  ++logged_;
  answers_.push_back(answer);
  if (answers_.size() < pairs_.size()) return std::optional<ComparisonSet>();
  completed_ = round_;
  return std::optional<ComparisonSet>(ComparisonsOf(round_, labeler_id_, answers_));
}

uint64_t PersonComparisons::answers_logged() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return logged_;
}

int64_t PersonComparisons::completed_round() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return completed_;
}

}  // namespace clrvis
