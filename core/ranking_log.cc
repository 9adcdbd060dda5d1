#include "core/ranking_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/files.h"

namespace clrvis {
namespace {

// "states": [[id, [x, ...]], ...]: one finite observation of one size for every clustered
// state, and no other
Status ParseStates(const nlohmann::json& j, const std::string& where, LoggedRanking* r) {
  const std::string expected = where + ": states must be [[state id, [numbers]], ...]";
  if (!j.is_array()) return InvalidArgument(expected);
  size_t dim = 0;
  for (const nlohmann::json& entry : j) {
    if (!entry.is_array() || entry.size() != 2 || !entry[0].is_number_unsigned() ||
        !entry[1].is_array() || entry[1].empty()) {
      return InvalidArgument(expected);
    }
    std::vector<float> state;
    for (const nlohmann::json& x : entry[1]) {
      if (!x.is_number() || !std::isfinite(x.get<double>()) ||
          std::abs(x.get<double>()) > std::numeric_limits<float>::max()) {
        return InvalidArgument(where + ": a state holds a value that is not a finite number");
      }
      state.push_back(static_cast<float>(x.get<double>()));
    }
    if (dim != 0 && state.size() != dim) {
      return InvalidArgument(where + ": the states are not all of one size");
    }
    dim = state.size();
    if (!r->states.emplace(entry[0].get<uint64_t>(), std::move(state)).second) {
      return InvalidArgument(where + ": state " + entry[0].dump() + " is given twice");
    }
  }
  size_t clustered = 0;
  for (const auto& cluster : r->clusters) {
    for (uint64_t id : cluster) {
      ++clustered;
      if (r->states.count(id) == 0) {
        return InvalidArgument(where + ": ranked state " + std::to_string(id) + " has no state");
      }
    }
  }
  if (clustered != r->states.size()) {
    return InvalidArgument(where + ": states holds states that are not ranked");
  }
  return Status::Ok();
}

StatusOr<LoggedRanking> ParseRecord(const std::string& line, const std::string& where) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return InvalidArgument(where + ": not a JSON object");
  LoggedRanking r;
  const auto seconds = j.find("human_seconds");
  if (seconds == j.end() || !seconds->is_number() || !(seconds->get<double>() > 0) ||
      !std::isfinite(seconds->get<double>())) {
    return InvalidArgument(where + ": human_seconds must be a number > 0");
  }
  r.human_seconds = seconds->get<double>();
  for (const char* key : {"round", "iteration"}) {
    const auto round = j.find(key);
    if (round == j.end()) continue;
    if (!round->is_number_unsigned() || round->get<uint64_t>() > UINT32_MAX) {
      return InvalidArgument(where + ": " + key + " must be a round number");
    }
    r.round = round->get<uint32_t>();
    break;
  }
  if (j.contains("env")) {
    if (!j["env"].is_string()) return InvalidArgument(where + ": env must be a string");
    r.env = j["env"].get<std::string>();
  }
  if (j.contains("labeler_id")) {
    if (!j["labeler_id"].is_string()) {
      return InvalidArgument(where + ": labeler_id must be a string");
    }
    r.labeler_id = j["labeler_id"].get<std::string>();
  }
  if (j.contains("clusters")) {
    try {
      r.clusters = j["clusters"].get<std::vector<std::vector<uint64_t>>>();
    } catch (const nlohmann::json::exception&) {
      return InvalidArgument(where + ": clusters must be lists of state ids");
    }
  }
  if (j.contains("states")) CLRVIS_RETURN_IF_ERROR(ParseStates(j["states"], where, &r));
  return r;
}

}  // namespace

StatusOr<std::vector<LoggedRanking>> ReadRankingLog(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound("cannot read the ranking log '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::vector<LoggedRanking> out;
  size_t begin = 0;
  int line_number = 0;
  while (begin < text.size()) {
    const size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;  // torn tail: the ranking was never acknowledged
    const std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    CLRVIS_ASSIGN_OR_RETURN(LoggedRanking r,
                            ParseRecord(line, path + ":" + std::to_string(line_number)));
    r.line = line_number;
    out.push_back(std::move(r));
  }
  return out;
}

StatusOr<std::vector<HumanRanking>> LoggedRankingsOf(const std::string& path, uint32_t round) {
  CLRVIS_ASSIGN_OR_RETURN(std::vector<LoggedRanking> records, ReadRankingLog(path));
  std::vector<HumanRanking> rankings;
  for (LoggedRanking& r : records) {
    if (!r.round || *r.round != round || r.clusters.empty()) continue;
    HumanRanking h;
    h.ranking.round = round;
    h.ranking.labeler_id = r.labeler_id.empty() ? "human" : r.labeler_id;
    h.ranking.labeler_kind = "human";
    h.ranking.human_seconds = r.human_seconds;
    h.ranking.clusters = std::move(r.clusters);
    h.states = std::move(r.states);
    rankings.push_back(std::move(h));
  }
  return rankings;
}

StatusOr<std::unique_ptr<RankingLogWriter>> RankingLogWriter::Open(const std::string& path,
                                                                   const std::string& env) {
  const bool existed = PathExists(path);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return IoError("cannot open '" + path + "': " + std::strerror(errno));
  std::unique_ptr<RankingLogWriter> writer(new RankingLogWriter(path, env, fd));
  if (!existed) CLRVIS_RETURN_IF_ERROR(SyncParentDirectory(path));
  return writer;
}

RankingLogWriter::~RankingLogWriter() { ::close(fd_); }

Status RankingLogWriter::Append(const ClusterRanking& r, const StateObservations& states) {
  // floats go out as doubles: JSON's shortest text of a double reads back to the same float
  nlohmann::json ranked = nlohmann::json::array();
  for (const auto& cluster : r.clusters) {
    for (uint64_t id : cluster) {
      const auto it = states.find(id);
      if (it == states.end() || it->second.empty()) {
        return InvalidArgument("round " + std::to_string(r.round) + ": ranked state " +
                               std::to_string(id) + " has no observation to log");
      }
      ranked.push_back(nlohmann::json::array({id, it->second}));
    }
  }
  const std::string line =
      nlohmann::json{{"round", r.round},           {"env", env_},
                     {"labeler_id", r.labeler_id}, {"human_seconds", r.human_seconds},
                     {"clusters", r.clusters},     {"states", std::move(ranked)}}
          .dump() +
      "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  // after a failed write the log may end in a part of a line: nothing more goes after it
  if (!failed_.ok()) return failed_;
  Status written = WriteAll(fd_, line.data(), line.size(), path_);
  if (written.ok() && ::fdatasync(fd_) != 0) {
    written = IoError("cannot sync '" + path_ + "': " + std::strerror(errno));
  }
  if (!written.ok()) failed_ = written.WithContext("the ranking log can no longer be written");
  return written.ok() ? written : failed_;
}

}  // namespace clrvis
