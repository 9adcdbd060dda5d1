#include "learner/comparison_dataset.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/binary_io.h"
#include "core/crc32.h"
#include "core/files.h"

namespace clrvis {
namespace {

constexpr uint32_t kMagic = 0x31445243;  // "CRD1"
constexpr uint32_t kStates = 1, kRanking = 2, kComparisons = 3;
constexpr uint32_t kMaxPayload = 256u << 20;

std::vector<uint8_t> EncodeStates(const std::vector<uint64_t>& ids, const Eigen::MatrixXd& s) {
  BinaryWriter w;
  w.U64(ids.size());
  for (uint64_t id : ids) w.U64(id);
  w.F64s(s.data(), static_cast<size_t>(s.size()));
  return w.bytes();
}

std::vector<uint8_t> EncodeRanking(const ClusterRanking& r) {
  BinaryWriter w;
  w.U64(r.round);
  w.Str(r.labeler_id);
  w.Str(r.labeler_kind);
  w.F64(r.human_seconds);
  w.U64(r.clusters.size());
  for (const auto& c : r.clusters) {
    w.U64(c.size());
    for (uint64_t id : c) w.U64(id);
  }
  return w.bytes();
}

std::vector<uint8_t> EncodeComparisons(const ComparisonSet& c) {
  BinaryWriter w;
  w.U64(c.round);
  w.Str(c.labeler_id);
  w.F64(c.human_seconds);
  w.U64(c.pairs.size());
  for (const auto& p : c.pairs) {
    w.U64(p.first);
    w.U64(p.second);
    w.F64(p.preference);
  }
  return w.bytes();
}

std::string KindKey(uint32_t type, const std::string& labeler) {
  return std::to_string(type) + ":" + labeler;
}

// The size of the whole, CRC-correct record at `pos`, or 0 if there is none there.
size_t RecordAt(const std::vector<uint8_t>& bytes, size_t pos) {
  uint32_t header[3];
  if (bytes.size() - pos < sizeof(header) + 4) return 0;
  std::memcpy(header, bytes.data() + pos, sizeof(header));
  const uint32_t length = header[2];
  if (header[0] != kMagic || length > kMaxPayload ||
      bytes.size() - pos - sizeof(header) - 4 < length) {
    return 0;
  }
  uint32_t crc = 0;
  std::memcpy(&crc, bytes.data() + pos + sizeof(header) + length, 4);
  if (Crc32(bytes.data() + pos + 4, 8 + length) != crc) return 0;
  return sizeof(header) + length + 4;
}

// Whole records that start after the damaged one at `pos` (found by their magic and CRC):
// none for a torn tail, some for damage in the middle of the log.
size_t RecordsAfter(const std::vector<uint8_t>& bytes, size_t pos) {
  size_t count = 0;
  for (size_t q = pos + 1; q + 16 <= bytes.size();) {
    const size_t n = RecordAt(bytes, q);
    if (n == 0) {
      ++q;
    } else {
      ++count;
      q += n;
    }
  }
  return count;
}

}  // namespace

StatusOr<std::unique_ptr<ComparisonDataset>> ComparisonDataset::Open(const std::string& path,
                                                                     int obs_dim) {
  if (obs_dim < 1) return InvalidArgument("comparison dataset needs obs_dim >= 1");
  std::unique_ptr<ComparisonDataset> d(new ComparisonDataset(obs_dim));
  d->path_ = path;
  if (path.empty()) return d;
  const bool existed = PathExists(path);
  d->fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (d->fd_ < 0) {
    return IoError("cannot open comparison dataset '" + path + "': " + std::strerror(errno));
  }
  if (!existed) CLRVIS_RETURN_IF_ERROR(SyncParentDirectory(path));
  CLRVIS_RETURN_IF_ERROR(d->Load());
  return d;
}

ComparisonDataset::~ComparisonDataset() {
  if (fd_ >= 0) ::close(fd_);
}

Status ComparisonDataset::Load() {
  std::vector<uint8_t> bytes;
  {
    struct stat st;
    if (::fstat(fd_, &st) != 0) return IoError("cannot stat '" + path_ + "'");
    bytes.resize(static_cast<size_t>(st.st_size));
    size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n =
          ::pread(fd_, bytes.data() + done, bytes.size() - done, static_cast<off_t>(done));
      if (n <= 0) return IoError("cannot read '" + path_ + "': " + std::strerror(errno));
      done += static_cast<size_t>(n);
    }
  }
  size_t pos = 0;
  while (pos < bytes.size()) {
    const size_t n = RecordAt(bytes, pos);
    if (n == 0) break;  // torn or damaged: see below
    uint32_t type = 0;
    std::memcpy(&type, bytes.data() + pos + 4, 4);
    const std::vector<uint8_t> payload(bytes.begin() + pos + 12, bytes.begin() + pos + n - 4);
    Status applied = Apply(type, payload);
    if (!applied.ok()) return applied.WithContext("comparison dataset '" + path_ + "'");
    pos += n;
  }
  if (const size_t after = pos < bytes.size() ? RecordsAfter(bytes, pos) : 0; after > 0) {
    // damage in the middle: the records after it were acknowledged. Nothing is cut; the bytes
    // from the damage on are copied aside (for recovery by hand) and the learner stops.
    const std::string aside = path_ + ".from-" + std::to_string(pos);
    CLRVIS_RETURN_IF_ERROR(ReplaceFile(aside, bytes.data() + pos, bytes.size() - pos));
    return DataLoss("comparison dataset '" + path_ + "': the record at offset " +
                    std::to_string(pos) + " is damaged and " + std::to_string(after) +
                    " whole record(s) follow it; the log is left as it is and its bytes from "
                    "offset " +
                    std::to_string(pos) + " on are copied to '" + aside +
                    "'. To go on without them: truncate -s " + std::to_string(pos) + " " + path_);
  }
  tail_bytes_ = bytes.size() - pos;  // a torn tail: never acknowledged
  if (tail_bytes_ > 0 && ::ftruncate(fd_, static_cast<off_t>(pos)) != 0) {
    return IoError("cannot cut the torn tail of '" + path_ + "': " + std::strerror(errno));
  }
  return Status::Ok();
}

Status ComparisonDataset::Append(uint32_t type, const std::vector<uint8_t>& payload) {
  if (fd_ < 0) return Status::Ok();
  // after a failed write the file may end in a part of a record: nothing more is appended
  if (!failed_.ok()) return failed_;
  std::vector<uint8_t> record(12 + payload.size() + 4);
  const uint32_t header[3] = {kMagic, type, static_cast<uint32_t>(payload.size())};
  std::memcpy(record.data(), header, 12);
  std::memcpy(record.data() + 12, payload.data(), payload.size());
  const uint32_t crc = Crc32(record.data() + 4, 8 + payload.size());
  std::memcpy(record.data() + 12 + payload.size(), &crc, 4);
  Status written = WriteAll(fd_, record.data(), record.size(), path_);
  if (written.ok() && ::fdatasync(fd_) != 0) {
    written = IoError("cannot sync '" + path_ + "': " + std::strerror(errno));
  }
  if (!written.ok()) {
    failed_ = written.WithContext("the comparison dataset can no longer be written");
    return failed_;
  }
  return Status::Ok();
}

Status ComparisonDataset::CheckRankingIds(const ClusterRanking& r) const {
  for (size_t c = 0; c < r.clusters.size(); ++c) {
    for (uint64_t id : r.clusters[c]) {
      if (!HasState(id)) {
        return InvalidArgument("ranking of round " + std::to_string(r.round) + ": cluster " +
                               std::to_string(c + 1) + " names unknown state " +
                               std::to_string(id));
      }
    }
  }
  return Status::Ok();
}

Status ComparisonDataset::Apply(uint32_t type, const std::vector<uint8_t>& payload) {
  BinaryReader r(payload, path_.empty() ? "memory" : path_);
  if (type == kStates) {
    const uint64_t n = r.U64();
    if (!r.status().ok() || n > payload.size() / 8) return InvalidArgument("bad states record");
    std::vector<uint64_t> ids(n);
    for (auto& id : ids) id = r.U64();
    const std::vector<double> values = r.F64s();
    if (!r.status().ok() || values.size() != n * static_cast<uint64_t>(obs_dim_)) {
      return InvalidArgument("states record does not match obs_dim " + std::to_string(obs_dim_));
    }
    for (uint64_t k = 0; k < n; ++k) {
      if (index_.count(ids[k]) != 0) continue;
      index_.emplace(ids[k], index_.size());
      states_.insert(states_.end(), values.begin() + k * obs_dim_,
                     values.begin() + (k + 1) * obs_dim_);
    }
    return Status::Ok();
  }
  if (type == kRanking) {
    ClusterRanking k;
    k.round = static_cast<uint32_t>(r.U64());
    k.labeler_id = r.Str();
    k.labeler_kind = r.Str();
    k.human_seconds = r.F64();
    const uint64_t m = r.U64();
    for (uint64_t c = 0; c < m && r.status().ok(); ++c) {
      const uint64_t size = r.U64();
      if (size > payload.size() / 8) {
        r.Fail("cluster size");
        break;
      }
      std::vector<uint64_t> ids(size);
      for (auto& id : ids) id = r.U64();
      k.clusters.push_back(std::move(ids));
    }
    if (!r.status().ok()) return r.status();
    rankings_.push_back(std::move(k));
    const ClusterRanking& added = rankings_.back();
    seen_feedback_.emplace(added.round, KindKey(kRanking, added.labeler_id));
    human_seconds_ += rankings_.back().human_seconds;
    return Status::Ok();
  }
  if (type == kComparisons) {
    ComparisonSet c;
    c.round = static_cast<uint32_t>(r.U64());
    c.labeler_id = r.Str();
    c.human_seconds = r.F64();
    const uint64_t n = r.U64();
    if (!r.status().ok() || n > payload.size() / 24) return InvalidArgument("bad comparisons");
    c.pairs.resize(n);
    for (auto& p : c.pairs) {
      p.first = r.U64();
      p.second = r.U64();
      p.preference = static_cast<float>(r.F64());
    }
    if (!r.status().ok()) return r.status();
    num_pairs_ += c.pairs.size();
    human_seconds_ += c.human_seconds;
    seen_feedback_.emplace(c.round, KindKey(kComparisons, c.labeler_id));
    comparison_sets_.push_back(std::move(c));
    return Status::Ok();
  }
  return InvalidArgument("unknown record type " + std::to_string(type));
}

Status ComparisonDataset::AddStates(const std::vector<uint64_t>& ids,
                                    const Eigen::MatrixXd& states) {
  if (states.rows() != obs_dim_ || states.cols() != static_cast<Eigen::Index>(ids.size())) {
    return InvalidArgument("states of " + std::to_string(states.rows()) + "x" +
                           std::to_string(states.cols()) + " for " + std::to_string(ids.size()) +
                           " ids, expected " + std::to_string(obs_dim_) + " rows");
  }
  std::vector<uint64_t> fresh_ids;
  std::vector<Eigen::Index> fresh_cols;
  std::set<uint64_t> in_batch;
  for (size_t k = 0; k < ids.size(); ++k) {
    if (!states.col(static_cast<Eigen::Index>(k)).allFinite()) {
      return InvalidArgument("state " + std::to_string(ids[k]) + " has non-finite values");
    }
    if (HasState(ids[k])) {
      const Eigen::Map<const Eigen::VectorXd> old(State(ids[k]), obs_dim_);
      if (old != states.col(static_cast<Eigen::Index>(k))) {
        return InvalidArgument("state " + std::to_string(ids[k]) +
                               " is already stored with another vector");
      }
      continue;
    }
    if (!in_batch.insert(ids[k]).second) {
      return InvalidArgument("state " + std::to_string(ids[k]) + " appears twice in the batch");
    }
    fresh_ids.push_back(ids[k]);
    fresh_cols.push_back(static_cast<Eigen::Index>(k));
  }
  if (fresh_ids.empty()) return Status::Ok();
  Eigen::MatrixXd fresh(obs_dim_, static_cast<Eigen::Index>(fresh_ids.size()));
  for (size_t k = 0; k < fresh_cols.size(); ++k) {
    fresh.col(static_cast<Eigen::Index>(k)) = states.col(fresh_cols[k]);
  }
  const std::vector<uint8_t> payload = EncodeStates(fresh_ids, fresh);
  CLRVIS_RETURN_IF_ERROR(Append(kStates, payload));
  return Apply(kStates, payload);
}

Status ComparisonDataset::AddRanking(const ClusterRanking& ranking) {
  CLRVIS_RETURN_IF_ERROR(ranking.Validate());
  CLRVIS_RETURN_IF_ERROR(CheckRankingIds(ranking));
  if (seen_feedback_.count({ranking.round, KindKey(kRanking, ranking.labeler_id)}) != 0) {
    return AlreadyExists("a ranking of round " + std::to_string(ranking.round) + " from '" +
                         ranking.labeler_id + "' is already stored");
  }
  const std::vector<uint8_t> payload = EncodeRanking(ranking);
  CLRVIS_RETURN_IF_ERROR(Append(kRanking, payload));
  return Apply(kRanking, payload);
}

Status ComparisonDataset::AddComparisons(const ComparisonSet& set) {
  CLRVIS_RETURN_IF_ERROR(set.Validate());
  for (size_t i = 0; i < set.pairs.size(); ++i) {
    for (uint64_t id : {set.pairs[i].first, set.pairs[i].second}) {
      if (!HasState(id)) {
        return InvalidArgument("comparisons of round " + std::to_string(set.round) + ": pair " +
                               std::to_string(i) + " names unknown state " + std::to_string(id));
      }
    }
  }
  if (seen_feedback_.count({set.round, KindKey(kComparisons, set.labeler_id)}) != 0) {
    return AlreadyExists("comparisons of round " + std::to_string(set.round) + " from '" +
                         set.labeler_id + "' are already stored");
  }
  const std::vector<uint8_t> payload = EncodeComparisons(set);
  CLRVIS_RETURN_IF_ERROR(Append(kComparisons, payload));
  return Apply(kComparisons, payload);
}

Eigen::MatrixXd ComparisonDataset::AllStates() const {
  return Eigen::Map<const Eigen::MatrixXd>(states_.data(), obs_dim_,
                                           static_cast<Eigen::Index>(index_.size()));
}

uint64_t ComparisonDataset::MaxStateId() const {
  uint64_t max = 0;
  for (const auto& [id, position] : index_) max = std::max(max, id);
  return max;
}

bool ComparisonDataset::HasFeedbackFor(uint32_t round) const {
  for (const auto& r : rankings_) {
    if (r.round == round) return true;
  }
  for (const auto& c : comparison_sets_) {
    if (c.round == round) return true;
  }
  return false;
}

}  // namespace clrvis
