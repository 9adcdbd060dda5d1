// Conversions between NodeReport (core/node_report.h) and NodeStatus, the status every node
// publishes about once a second. Total in both directions.
#pragma once

#include "core/node_report.h"
#include "idl/clrvis.h"

namespace clrvis {

msg::NodeStatus ToMessage(const NodeReport& report);
NodeReport FromMessage(const msg::NodeStatus& message);

}  // namespace clrvis
