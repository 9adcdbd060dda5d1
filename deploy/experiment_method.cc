#include "deploy/experiment_method.h"

#include <cstdlib>

namespace clrvis::cli {

std::string ExperimentMethod::Name() const {
  switch (kind) {
    case Kind::kClrvis:
      return "clrvis";
    case Kind::kDrlhp:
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
  const std::string prefix = "drlhp-";
  if (name.rfind(prefix, 0) == 0 && name.size() > prefix.size() &&
      name.size() <= prefix.size() + 12 &&
      name.find_first_not_of("0123456789", prefix.size()) == std::string::npos) {
    const int64_t total = std::strtoll(name.c_str() + prefix.size(), nullptr, 10);
    if (total > 0) return Drlhp(total);
  }
  return InvalidArgument("'" + name +
                         "' is not an experiment method (clrvis, drlhp, drlhp-N, "
                         "oracle)");
}

}  // namespace clrvis::cli
