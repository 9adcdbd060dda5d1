// Who does each unit of work the learner deals — a rollout slot of a policy, a sample slot of a
// round — from who held it and how it kept up (learner/work_ledger.h, learner/actor_roster.h).
// One rule for both kinds of unit and every occasion (a fresh rollout or round, a stall, a
// round asked again whole):
//   - a unit no one holds goes to the candidates in id order, round robin;
//   - a unit whose holder is live and not suspect stays with it;
//   - any other goes to another actor (WorkLedger::PickFor: rotating, never straight back).
// And each suspect on probation is given a copy of one of the units dealt, so that it can
// deliver and be trusted again (whichever copy comes first is kept: the same bytes).
// Who does the work never changes what it computes: units are logical ids
// (core/rollout_slot.h, core/sampling.h). Plain values; the caller records the deal in its
// ledger.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "learner/actor_roster.h"
#include "learner/work_ledger.h"

namespace clrvis {

// Who does each of `units` (in their order), by the rule above; `candidates` are the actors to
// deal to (ActorRoster::Dealable), not empty.
std::vector<std::string> DealUnits(const std::vector<uint32_t>& units,
                                   const std::vector<std::string>& candidates,
                                   const WorkLedger& ledger, const ActorRoster& roster,
                                   double now_s);

// The copies for the suspects on probation (ActorRoster::OnProbation): the i-th of them gets
// a copy of dealt unit i mod `dealt`, as (index of that unit in the deal, actor). None if
// nothing was dealt.
std::vector<std::pair<size_t, std::string>> ProbationCopies(
    size_t dealt, const std::vector<std::string>& probation);

}  // namespace clrvis
