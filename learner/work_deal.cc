#include "learner/work_deal.h"

namespace clrvis {

std::vector<std::string> DealUnits(const std::vector<uint32_t>& units,
                                   const std::vector<std::string>& candidates,
                                   const WorkLedger& ledger, const ActorRoster& roster,
                                   double now_s) {
  std::vector<std::string> to;
  to.reserve(units.size());
  size_t next = 0;  // the round robin over the candidates, for units no one holds
  for (uint32_t unit : units) {
    const std::string& holder = ledger.HolderOf(unit);
    if (holder.empty()) {
      to.push_back(candidates[next++ % candidates.size()]);
    } else if (roster.IsLive(holder, now_s) && !roster.IsSuspect(holder)) {
      to.push_back(holder);
    } else {
      to.push_back(ledger.PickFor(unit, holder, candidates));
    }
  }
  return to;
}

std::vector<std::pair<size_t, std::string>> ProbationCopies(
    size_t dealt, const std::vector<std::string>& probation) {
  std::vector<std::pair<size_t, std::string>> copies;
  for (size_t i = 0; i < probation.size() && dealt > 0; ++i) {
    copies.emplace_back(i % dealt, probation[i]);
  }
  return copies;
}

}  // namespace clrvis
