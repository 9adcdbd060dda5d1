// PageAnnouncer: what the launcher's terminal says of the labeling page of a run with a human
// labeler: its address with the page's token (which only that terminal shows), once for each
// round the page shows, read from the labeler's NodeStatus (its page port and shown round,
// core/node_report.h kPagePortCounter, kPageRoundCounter) rather than from its log. NodeStatus
// keeps the latest report only, so of two rounds shown within a status period the later is said.
// Plain value.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/node_report.h"

namespace clrvis {

class PageAnnouncer {
 public:
  // the page's host (labeler.human.host) and this session's token
  PageAnnouncer(std::string host, std::string token)
      : host_(std::move(host)), token_(std::move(token)) {}

  // "labeler: round N is on the page: http://HOST:PORT/?token=T" when `report` is a labeler's
  // that shows a round not said yet; otherwise nothing
  std::optional<std::string> Heard(const NodeReport& report);

 private:
  std::string host_, token_;
  std::optional<uint64_t> said_round_;
};

}  // namespace clrvis
