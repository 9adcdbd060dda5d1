#include "labeler/calibration.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace clrvis {
namespace {

void Summarise(RankingTimes* t) {
  std::vector<double> s = t->seconds;
  std::sort(s.begin(), s.end());
  const size_t n = s.size();
  double sum = 0;
  for (double x : s) sum += x;
  t->mean = sum / n;
  t->median = n % 2 == 1 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
  t->min = s.front();
  t->max = s.back();
  double ss = 0;
  for (double x : s) ss += (x - t->mean) * (x - t->mean);
  t->standard_error = n > 1 ? std::sqrt(ss / (n - 1) / n) : 0.0;
}

}  // namespace

StatusOr<std::map<std::string, RankingTimes>> CalibrateFromLogs(
    const std::vector<std::string>& files, const CalibrationOptions& options) {
  if (options.skip_first < 0) return InvalidArgument("skip_first must be >= 0");
  std::map<std::string, RankingTimes> out;
  for (const std::string& file : files) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return NotFound("cannot read the ranking log '" + file + "'");
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string text = buffer.str();
    size_t begin = 0;
    int line_number = 0, kept_in_file = 0;
    while (begin < text.size()) {
      const size_t end = text.find('\n', begin);
      if (end == std::string::npos) break;  // torn tail: the ranking was never acknowledged
      const std::string line = text.substr(begin, end - begin);
      begin = end + 1;
      ++line_number;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const std::string where = file + ":" + std::to_string(line_number);
      nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
      if (j.is_discarded() || !j.is_object()) {
        return InvalidArgument(where + ": not a JSON object");
      }
      if (!j.contains("human_seconds") || !j["human_seconds"].is_number() ||
          !(j["human_seconds"].get<double>() > 0) ||
          !std::isfinite(j["human_seconds"].get<double>())) {
        return InvalidArgument(where + ": human_seconds must be a number > 0");
      }
      if (j.contains("env") && !j["env"].is_string()) {
        return InvalidArgument(where + ": env must be a string");
      }
      if (kept_in_file++ < options.skip_first) continue;
      const std::string env = j.value("env", std::string());
      out[env].seconds.push_back(j["human_seconds"].get<double>());
    }
  }
  if (out.empty()) return InvalidArgument("the logs hold no rankings to calibrate from");
  for (auto& [env, times] : out) Summarise(&times);
  return out;
}

}  // namespace clrvis
