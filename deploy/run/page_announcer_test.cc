#include "deploy/run/page_announcer.h"

#include <gtest/gtest.h>

namespace clrvis {
namespace {

NodeReport Labeler(std::optional<uint64_t> port, std::optional<uint64_t> round) {
  NodeReport r;
  r.role = "labeler";
  r.node_id = "labeler";
  if (port) r.Add(kPagePortCounter, *port);
  if (round) r.Add(kPageRoundCounter, *round);
  return r;
}

TEST(PageAnnouncerTest, SaysEachRoundShownOnceWithTheToken) {
  PageAnnouncer page("127.0.0.1", "t0k");
  EXPECT_FALSE(page.Heard(Labeler(8123, std::nullopt)));  // no round on the page yet
  EXPECT_EQ(page.Heard(Labeler(8123, 0)),
            "labeler: round 0 is on the page: http://127.0.0.1:8123/?token=t0k");
  EXPECT_FALSE(page.Heard(Labeler(8123, 0)));  // the same round again: said already
  EXPECT_EQ(page.Heard(Labeler(8123, 2)),
            "labeler: round 2 is on the page: http://127.0.0.1:8123/?token=t0k");
  EXPECT_FALSE(page.Heard(Labeler(8123, 1)));  // an older report, late
}

TEST(PageAnnouncerTest, OnlyALabelersReportWithAPortCounts) {
  PageAnnouncer page("::1", "t");
  NodeReport learner = Labeler(8123, 0);
  learner.role = "learner";
  EXPECT_FALSE(page.Heard(learner));
  EXPECT_FALSE(page.Heard(Labeler(std::nullopt, 0)));  // a simulated labeler: no page
  EXPECT_FALSE(page.Heard(Labeler(0, 0)));
  EXPECT_FALSE(page.Heard(Labeler(70000, 0)));
  EXPECT_EQ(page.Heard(Labeler(9000, 0)),
            "labeler: round 0 is on the page: http://[::1]:9000/?token=t");
}

}  // namespace
}  // namespace clrvis
