#include "core/ranking_log.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace clrvis {
namespace {

// "states": [[id, [x, ...]], ...]: one finite observation of one size for every clustered
// state, and no other
Status ParseStates(const nlohmann::json& j, const std::string& where, LoggedRanking* r) {
  CLRVIS_ASSIGN_OR_RETURN(r->states, ParseObservations(j, where));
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
  CLRVIS_ASSIGN_OR_RETURN(const auto lines, ReadLogLines(path, "the ranking log"));
  std::vector<LoggedRanking> out;
  for (const auto& [number, line] : lines) {
    CLRVIS_ASSIGN_OR_RETURN(LoggedRanking r,
                            ParseRecord(line, path + ":" + std::to_string(number)));
    r.line = number;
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
  CLRVIS_ASSIGN_OR_RETURN(std::unique_ptr<DurableLines> lines,
                          DurableLines::Open(path, "the ranking log"));
  return std::unique_ptr<RankingLogWriter>(new RankingLogWriter(std::move(lines), env));
}

Status RankingLogWriter::Append(const ClusterRanking& r, const StateObservations& states) {
  std::vector<uint64_t> ranked;
  for (const auto& cluster : r.clusters)
    ranked.insert(ranked.end(), cluster.begin(), cluster.end());
  auto observed = ObservationsJson(ranked, states);
  if (!observed.ok()) {
    return InvalidArgument("round " + std::to_string(r.round) + ": ranked " +
                           observed.status().message());
  }
  return lines_->Append(nlohmann::json{{"round", r.round},
                                       {"env", env_},
                                       {"labeler_id", r.labeler_id},
                                       {"human_seconds", r.human_seconds},
                                       {"clusters", r.clusters},
                                       {"states", std::move(*observed)}}
                            .dump());
}

}  // namespace clrvis
