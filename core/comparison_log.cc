#include "core/comparison_log.h"

#include <cmath>

namespace clrvis {
namespace {

constexpr const char* kWhat = "the comparison log";

StatusOr<PairAnswer> ParseAnswer(const std::string& line, const std::string& where) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return InvalidArgument(where + ": not a JSON object");
  auto unsigned_field = [&](const char* key, uint64_t max, uint64_t* out) -> Status {
    const auto it = j.find(key);
    if (it == j.end() || !it->is_number_unsigned() || it->get<uint64_t>() > max) {
      return InvalidArgument(where + ": " + key + " must be a whole number up to " +
                             std::to_string(max));
    }
    *out = it->get<uint64_t>();
    return Status::Ok();
  };
  PairAnswer a;
  uint64_t round = 0, index = 0;
  CLRVIS_RETURN_IF_ERROR(unsigned_field("round", UINT32_MAX, &round));
  CLRVIS_RETURN_IF_ERROR(unsigned_field("index", 1u << 24, &index));
  CLRVIS_RETURN_IF_ERROR(unsigned_field("first", UINT64_MAX, &a.first));
  CLRVIS_RETURN_IF_ERROR(unsigned_field("second", UINT64_MAX, &a.second));
  a.round = static_cast<uint32_t>(round);
  a.index = static_cast<int>(index);
  if (a.first == a.second) return InvalidArgument(where + ": a pair compares two states");
  const auto choice = j.find("choice");
  if (choice == j.end() || !choice->is_string()) {
    return InvalidArgument(where + ": choice must be left, right, equal or skip");
  }
  auto parsed = PairChoiceOf(choice->get<std::string>());
  if (!parsed.ok()) return InvalidArgument(where + ": " + parsed.status().message());
  a.choice = *parsed;
  const auto seconds = j.find("seconds");
  if (seconds == j.end() || !seconds->is_number() || !(seconds->get<double>() > 0) ||
      !std::isfinite(seconds->get<double>())) {
    return InvalidArgument(where + ": seconds must be a number > 0");
  }
  a.seconds = seconds->get<double>();
  if (const auto env = j.find("env"); env != j.end()) {
    if (!env->is_string()) return InvalidArgument(where + ": env must be a string");
    a.env = env->get<std::string>();
  }
  const auto states = j.find("states");
  if (states == j.end()) return InvalidArgument(where + ": states are missing");
  CLRVIS_ASSIGN_OR_RETURN(a.states, ParseObservations(*states, where));
  if (a.states.size() != 2 || a.states.count(a.first) == 0 || a.states.count(a.second) == 0) {
    return InvalidArgument(where + ": states must hold the pair's two states");
  }
  return a;
}

}  // namespace

const char* PairChoiceName(PairChoice choice) {
  switch (choice) {
    case PairChoice::kLeft:
      return "left";
    case PairChoice::kRight:
      return "right";
    case PairChoice::kEqual:
      return "equal";
    case PairChoice::kSkip:
      return "skip";
  }
  return "?";
}

StatusOr<PairChoice> PairChoiceOf(const std::string& name) {
  for (PairChoice c :
       {PairChoice::kLeft, PairChoice::kRight, PairChoice::kEqual, PairChoice::kSkip}) {
    if (name == PairChoiceName(c)) return c;
  }
  return InvalidArgument("choice must be left, right, equal or skip, not '" + name + "'");
}

StatusOr<std::vector<PairAnswer>> ReadComparisonLog(const std::string& path) {
  CLRVIS_ASSIGN_OR_RETURN(const auto lines, ReadLogLines(path, kWhat));
  std::vector<PairAnswer> out;
  for (const auto& [number, line] : lines) {
    CLRVIS_ASSIGN_OR_RETURN(PairAnswer a, ParseAnswer(line, path + ":" + std::to_string(number)));
    a.line = number;
    out.push_back(std::move(a));
  }
  return out;
}

StatusOr<std::vector<PairAnswer>> LoggedAnswersOf(const std::string& path, uint32_t round) {
  CLRVIS_ASSIGN_OR_RETURN(std::vector<PairAnswer> all, ReadComparisonLog(path));
  std::vector<PairAnswer> out;
  for (PairAnswer& a : all) {
    if (a.round == round) out.push_back(std::move(a));
  }
  return out;
}

ComparisonSet ComparisonsOf(uint32_t round, const std::string& labeler_id,
                            const std::vector<PairAnswer>& answers) {
  ComparisonSet set;
  set.round = round;
  set.labeler_id = labeler_id;
  for (const PairAnswer& a : answers) {
    set.human_seconds += a.seconds;
    if (a.choice == PairChoice::kSkip) continue;
    const float preference = a.choice == PairChoice::kLeft    ? 1.f
                             : a.choice == PairChoice::kRight ? 0.f
                                                              : 0.5f;
    set.pairs.push_back({a.first, a.second, preference});
  }
  return set;
}

StatusOr<std::unique_ptr<ComparisonLogWriter>> ComparisonLogWriter::Open(const std::string& path,
                                                                         const std::string& env) {
  CLRVIS_ASSIGN_OR_RETURN(std::unique_ptr<DurableLines> lines, DurableLines::Open(path, kWhat));
  return std::unique_ptr<ComparisonLogWriter>(new ComparisonLogWriter(std::move(lines), env));
}

Status ComparisonLogWriter::Append(const std::string& labeler_id, const PairAnswer& a) {
  CLRVIS_ASSIGN_OR_RETURN(nlohmann::json states, ObservationsJson({a.first, a.second}, a.states));
  const nlohmann::json record = {{"round", a.round},
                                 {"env", env_},
                                 {"labeler_id", labeler_id},
                                 {"index", a.index},
                                 {"first", a.first},
                                 {"second", a.second},
                                 {"choice", PairChoiceName(a.choice)},
                                 {"seconds", a.seconds},
                                 {"states", std::move(states)}};
  return lines_->Append(record.dump());
}

}  // namespace clrvis
