// ComparisonDataset: every piece of human (or simulated) feedback of a run and the states it
// refers to, persisted in an append-only log so that no feedback is ever lost.
//
// Durability: Add*() returns OK only after the record is written and fdatasync'd; that is the
// acknowledgement. After a crash (kill -9 at any moment) Open() loads every acknowledged record
// and cuts off a torn last record (length or CRC mismatch), so later appends start clean. A
// damaged record with whole records after it (damage in the middle, not a torn write) is a
// DataLoss error: nothing is cut, the bytes from it on are copied to PATH.from-OFFSET. After
// a failed write or sync every later Add*() fails with that error: the caller stops.
// Validation: a ranking that names an unknown state id, puts an id in two clusters, or has
// fewer than two clusters is rejected with the reason and nothing is written; a ranking or
// comparison set repeated for the same round and labeler is refused as AlreadyExists.
// Record: magic "CRD1" | type u32 | length u32 | payload | crc32(type, length, payload).
// Not thread-safe: one owner (the learner).
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/feedback.h"
#include "core/status.h"

namespace clrvis {

class ComparisonDataset {
 public:
  // Opens the log at `path` (created if absent; empty path: memory only).
  static StatusOr<std::unique_ptr<ComparisonDataset>> Open(const std::string& path, int obs_dim);
  ~ComparisonDataset();
  ComparisonDataset(const ComparisonDataset&) = delete;
  ComparisonDataset& operator=(const ComparisonDataset&) = delete;

  // States (obs_dim x n) by id. An id already stored with the same vector is skipped; with
  // another vector it is an error and nothing of the batch is stored.
  Status AddStates(const std::vector<uint64_t>& ids, const Eigen::MatrixXd& states);
  Status AddRanking(const ClusterRanking& ranking);
  Status AddComparisons(const ComparisonSet& comparisons);

  bool HasState(uint64_t id) const { return index_.count(id) != 0; }
  // The stored vector of a known id (obs_dim values).
  const double* State(uint64_t id) const { return states_.data() + index_.at(id) * obs_dim_; }
  size_t num_states() const { return index_.size(); }
  // The largest stored state id (0 if none).
  uint64_t MaxStateId() const;
  // Whether feedback (a ranking or a comparison set) of `round` is stored.
  bool HasFeedbackFor(uint32_t round) const;
  const std::vector<ClusterRanking>& rankings() const { return rankings_; }
  const std::vector<ComparisonSet>& comparison_sets() const { return comparison_sets_; }
  size_t num_pairs() const { return num_pairs_; }
  double human_seconds() const { return human_seconds_; }
  int obs_dim() const { return obs_dim_; }
  // All stored states, obs_dim x num_states (for input statistics).
  Eigen::MatrixXd AllStates() const;
  // Bytes of a torn tail cut off by the last Open(), 0 if the log was whole.
  size_t recovered_tail_bytes() const { return tail_bytes_; }

 private:
  explicit ComparisonDataset(int obs_dim) : obs_dim_(obs_dim) {}
  Status Load();
  Status Append(uint32_t type, const std::vector<uint8_t>& payload);
  // applies an encoded record (from the log, or just appended to it)
  Status Apply(uint32_t type, const std::vector<uint8_t>& payload);
  Status CheckRankingIds(const ClusterRanking& ranking) const;

  int obs_dim_;
  std::string path_;
  int fd_ = -1;
  std::vector<double> states_;                  // obs_dim per state, in arrival order
  std::unordered_map<uint64_t, size_t> index_;  // id -> position
  std::vector<ClusterRanking> rankings_;
  std::vector<ComparisonSet> comparison_sets_;
  std::set<std::pair<uint32_t, std::string>> seen_feedback_;  // (round, labeler) per kind
  size_t num_pairs_ = 0;
  double human_seconds_ = 0;
  size_t tail_bytes_ = 0;
  Status failed_;  // the first failed write: the file may end in a part of a record
};

}  // namespace clrvis
