// One rule deals every unit of the learner's work: a unit no one holds goes round robin in id
// order, one whose holder keeps up stays with it, any other goes to another actor (never
// straight back); each suspect on probation gets a copy of a dealt unit.
#include "learner/work_deal.h"

#include <gtest/gtest.h>

namespace clrvis {
namespace {

using Ids = std::vector<std::string>;
using Units = std::vector<uint32_t>;

TEST(WorkDealTest, UnitsNoOneHoldsGoRoundRobinInIdOrder) {
  ActorRoster roster(3.0);
  for (const char* a : {"a", "b", "c"}) roster.Heard(a, 0.0);
  WorkLedger ledger;
  EXPECT_EQ(DealUnits({0, 1, 2, 3, 4}, roster.Dealable(0.0), ledger, roster, 0.0),
            (Ids{"a", "b", "c", "a", "b"}));
  // the round robin is over the units no one holds: a held unit between them takes no turn
  ledger.Deal(1, "c", 0.0);
  EXPECT_EQ(DealUnits({0, 1, 2}, roster.Dealable(0.0), ledger, roster, 0.0), (Ids{"a", "c", "b"}));
}

TEST(WorkDealTest, AHolderThatKeepsUpKeepsItsUnitAndAnyOtherLosesIt) {
  ActorRoster roster(3.0);
  for (const char* a : {"a", "b", "c"}) roster.Heard(a, 0.0);
  WorkLedger ledger;
  ledger.Deal(0, "a", 0.0);
  ledger.Deal(1, "b", 0.0);
  ledger.Deal(2, "c", 0.0);
  roster.Suspect("b", 1.0);  // sat on its unit
  roster.Heard("a", 2.5);
  roster.Heard("b", 2.5);  // c is not heard again: gone at 4 s
  const double now = 4.0;
  const Ids to = DealUnits({0, 1, 2}, roster.Dealable(now), ledger, roster, now);
  EXPECT_EQ(to[0], "a");  // live and trusted: stays
  EXPECT_NE(to[1], "b");  // suspect: never straight back
  EXPECT_NE(to[2], "c");  // gone
  EXPECT_EQ(to[1], ledger.PickFor(1, "b", roster.Dealable(now)));
  EXPECT_EQ(to[2], ledger.PickFor(2, "c", roster.Dealable(now)));
}

TEST(WorkDealTest, EachSuspectOnProbationCopiesADealtUnit) {
  EXPECT_EQ(ProbationCopies(2, {"x", "y", "z"}),
            (std::vector<std::pair<size_t, std::string>>{{0, "x"}, {1, "y"}, {0, "z"}}));
  EXPECT_TRUE(ProbationCopies(0, {"x"}).empty());  // nothing dealt: nothing to copy
  EXPECT_TRUE(ProbationCopies(3, {}).empty());
}

}  // namespace
}  // namespace clrvis
