// Conversions between the feedback values of core/feedback.h and their DDS messages. FromMessage
// validates (core/feedback.h's rules) and rejects what does not pass.
#pragma once

#include "core/feedback.h"
#include "idl/clrvis.h"

namespace clrvis {

msg::ClusterRanking ToMessage(const ClusterRanking& ranking);
StatusOr<ClusterRanking> FromMessage(const msg::ClusterRanking& message);
msg::Comparisons ToMessage(const ComparisonSet& set);
StatusOr<ComparisonSet> FromMessage(const msg::Comparisons& message);

}  // namespace clrvis
