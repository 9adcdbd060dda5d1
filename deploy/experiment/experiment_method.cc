#include "deploy/experiment/experiment_method.h"

#include <cstdlib>

namespace clrvis::cli {

std::string ExperimentMethod::Name() const {
  switch (kind) {
    case Kind::kClrvis:
      return ranked_clusters > 0 ? "clrvis-m" + std::to_string(ranked_clusters) : "clrvis";
    case Kind::kDrlhp:
      if (drlhp_per_round > 0) return "drlhp-r" + std::to_string(drlhp_per_round);
      return drlhp_total > 0 ? "drlhp-" + std::to_string(drlhp_total) : "drlhp";
    case Kind::kOracle:
      return "oracle";
  }
  return "?";
}

StatusOr<ExperimentMethod> ExperimentMethod::Parse(const std::string& name) {
  if (name == "clrvis") return Clrvis();
  if (name == "drlhp") return Drlhp();
  if (name == "oracle") return Oracle();
  // a positive number of at most `digits` digits after `prefix`, or 0
  auto number_after = [&name](const std::string& prefix, size_t digits) -> int64_t {
    if (name.rfind(prefix, 0) != 0 || name.size() <= prefix.size() ||
        name.size() > prefix.size() + digits ||
        name.find_first_not_of("0123456789", prefix.size()) != std::string::npos) {
      return 0;
    }
    return std::strtoll(name.c_str() + prefix.size(), nullptr, 10);
  };
  if (const int64_t m = number_after("clrvis-m", 4); m > 0) {
    return Clrvis(static_cast<int>(m));
  }
  if (const int64_t b = number_after("drlhp-r", 6); b > 0) {
    return DrlhpPerRound(static_cast<int>(b));
  }
  if (const int64_t total = number_after("drlhp-", 12); total > 0) return Drlhp(total);
  return InvalidArgument("'" + name +
                         "' is not an experiment method (clrvis, clrvis-mM, drlhp, drlhp-N, "
                         "drlhp-rB, oracle)");
}

}  // namespace clrvis::cli
