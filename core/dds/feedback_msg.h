// Conversions between the feedback values of core/feedback.h and their DDS messages. Total in
// both directions: the learner validates what it takes (ClusterRanking::Validate,
// ComparisonSet::Validate).
#pragma once

#include "core/feedback.h"
#include "idl/clrvis.h"

namespace clrvis {

msg::ClusterRanking ToMessage(const ClusterRanking& ranking);
ClusterRanking FromMessage(const msg::ClusterRanking& message);
msg::Comparisons ToMessage(const ComparisonSet& set);
ComparisonSet FromMessage(const msg::Comparisons& message);

}  // namespace clrvis
