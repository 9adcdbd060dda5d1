// RUN/session.json: how to reach the nodes of a run while it runs. `clrvis run` writes it
// (atomically) each time it starts or resumes the run, whose partition is new every time:
// domain, partition, run id, keystore, peers, discovery server, whether it is loopback only.
// `clrvis status RUN` and the dashboard read it instead of asking for them. Nothing in it is
// a secret (the nodes' argv hold the same); the labeling page's token is never in it.
#pragma once

#include <string>

#include "core/dds/participant.h"
#include "core/status.h"

namespace clrvis::cli {

Status WriteSession(const std::string& run_dir, const dds::DdsOverrides& dds);
// An error names the file and the field that is wrong (it may be anyone's file).
StatusOr<dds::DdsOverrides> ReadSession(const std::string& run_dir);

}  // namespace clrvis::cli
