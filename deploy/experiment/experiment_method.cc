#include "deploy/experiment/experiment_method.h"

#include <cstdlib>
#include <utility>

namespace clrvis::cli {
namespace {

using Ablation = ExperimentMethod::Ablation;
const std::pair<Ablation, const char*> kAblationNames[] = {
    {Ablation::kNoMixedPolicy, "clrvis-nomix"},
    {Ablation::kContrastiveOnly, "clrvis-contrastive"},
    {Ablation::kRewardOnly, "clrvis-reward"}};

}  // namespace

std::string ExperimentMethod::Name() const {
  switch (kind) {
    case Kind::kClrvis:
      if (ranked_clusters > 0) return "clrvis-m" + std::to_string(ranked_clusters);
      if (noise_percent > 0) return "clrvis-n" + std::to_string(noise_percent);
      for (const auto& [variant, name] : kAblationNames) {
        if (variant == ablation) return name;
      }
      return "clrvis";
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
  for (const auto& [variant, variant_name] : kAblationNames) {
    if (name == variant_name) return ClrvisWithout(variant);
  }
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
  if (const int64_t p = number_after("clrvis-n", 2); p > 0) {
    return NoisyClrvis(static_cast<int>(p));
  }
  if (const int64_t b = number_after("drlhp-r", 6); b > 0) {
    return DrlhpPerRound(static_cast<int>(b));
  }
  if (const int64_t total = number_after("drlhp-", 12); total > 0) return Drlhp(total);
  return InvalidArgument("'" + name +
                         "' is not an experiment method (clrvis, clrvis-mM, clrvis-nomix, "
                         "clrvis-contrastive, clrvis-reward, clrvis-nP, drlhp, drlhp-N, drlhp-rB, "
                         "oracle)");
}

}  // namespace clrvis::cli
