#include "core/ranking_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/files.h"

namespace clrvis {
namespace {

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

StatusOr<std::vector<ClusterRanking>> LoggedRankingsOf(const std::string& path, uint32_t round) {
  CLRVIS_ASSIGN_OR_RETURN(std::vector<LoggedRanking> records, ReadRankingLog(path));
  std::vector<ClusterRanking> rankings;
  for (const LoggedRanking& r : records) {
    if (!r.round || *r.round != round || r.clusters.empty()) continue;
    ClusterRanking ranking;
    ranking.round = round;
    ranking.labeler_id = r.labeler_id.empty() ? "human" : r.labeler_id;
    ranking.labeler_kind = "human";
    ranking.human_seconds = r.human_seconds;
    ranking.clusters = r.clusters;
    rankings.push_back(std::move(ranking));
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

Status RankingLogWriter::Append(const ClusterRanking& r) {
  const std::string line = nlohmann::json{{"round", r.round},
                                          {"env", env_},
                                          {"labeler_id", r.labeler_id},
                                          {"human_seconds", r.human_seconds},
                                          {"clusters", r.clusters}}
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
