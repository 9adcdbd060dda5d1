// How often the oracle agrees with a ranking of clusters: of the (better, worse) state pairs the
// ranking implies (every state of a higher cluster beats every state of a lower one: what the
// reward model is fitted on, ClusterRanking::NumImpliedComparisons of them), the fraction whose
// oracle rewards are in that order, a tie counting half. 1: every implied comparison right;
// 0.5: no better than a coin. The measure of a map's use to a simulated person beside the
// neighbour reward gap (embedder/map_quality.h): bench/encoder_budget. Pure function.
#pragma once

#include <cstdint>
#include <functional>

#include "core/feedback.h"
#include "core/status.h"

namespace clrvis {

// `oracle(id)` is the oracle reward of state `id`; an error if the ranking implies no pair.
StatusOr<double> OracleAgreement(const ClusterRanking& ranking,
                                 const std::function<double(uint64_t)>& oracle);

}  // namespace clrvis
