#include "deploy/run/page_announcer.h"

#include "core/http/page_guard.h"

namespace clrvis {

std::optional<std::string> PageAnnouncer::Heard(const NodeReport& report) {
  if (report.role != "labeler") return std::nullopt;
  const std::optional<uint64_t> port = report.Counter(kPagePortCounter);
  const std::optional<uint64_t> round = report.Counter(kPageRoundCounter);
  if (!port || *port == 0 || *port > 65535 || !round) return std::nullopt;
  if (said_round_ && *round <= *said_round_) return std::nullopt;
  said_round_ = *round;
  return "labeler: round " + std::to_string(*round) +
         " is on the page: " + PageUrl(host_, static_cast<int>(*port), token_);
}

}  // namespace clrvis
