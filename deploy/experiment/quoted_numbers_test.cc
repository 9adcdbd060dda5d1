// The prose's quotes of the generated tables: at the prose's rounding, bounds alike, the
// unchecked regions skipped and their markers checked.
#include "deploy/experiment/quoted_numbers.h"

#include <gtest/gtest.h>

namespace clrvis::cli {
namespace {

const std::string kBlock =
    "<!-- clrvis tables: a -->\n\n"
    "| a - b [95%] | final | s* |\n"
    "| -0.367 [-0.634, -0.107] | -426.289 ± 188.766 | > 900.0 [88.4, > 900.0] |\n"
    "| 1.31x [0.00x, 7.88x] | -3.111 ± 0.610 | 267.7 [222.0, 582.1] |\n"
    "\n| experiment | paired p | p (rises) | P(modelled < break-even) | seeds CLRVis ends ahead |\n"
    "|---|---|---|---|---|\n"
    "| reacher | 0.3534 | 0.0082 | 0.854 | 4 of 10 |\n"
    "<!-- /clrvis tables -->\n";

std::vector<std::string> Unquoted(const std::string& prose_before, const std::string& after = "") {
  auto u = UnquotedNumbers(prose_before + kBlock + after);
  EXPECT_TRUE(u.ok()) << u.status().ToString();
  std::vector<std::string> texts;
  if (u.ok()) {
    for (const UnquotedNumber& n : *u) texts.push_back(std::to_string(n.line) + ": " + n.text);
  }
  return texts;
}

TEST(QuotedNumbersTest, TheProseQuotesTheTablesAtItsOwnRounding) {
  EXPECT_TRUE(Unquoted("joined: -0.37 [-0.63, -0.11], final -426 ± 189 and -3.11 ± 0.61;\n"
                       "1.3x [0, 7.9x]; s* 268 [222, 582], > 900 [88, > 900].\n")
                  .empty());
  // a digit off, a number the tables do not hold, a bound dropped: each named with its line
  EXPECT_EQ(
      Unquoted("# R\n\n-0.38 [-0.63, -0.11] and -426 ± 190\n", "then 900 [88, 900].\n"),
      (std::vector<std::string>{"3: -0.38 [-0.63, -0.11]", "3: -426 ± 190", "14: 900 [88, 900]"}));
  // a p: a cell of a column headed by the word p, at the prose's rounding
  EXPECT_TRUE(Unquoted("paired p = 0.35, rising (p = 0.008).\n").empty());
  EXPECT_EQ(Unquoted("p = 0.36; P = 0.854 is no p; p = 0.854 is\n"),
            (std::vector<std::string>{"1: p = 0.36", "1: p = 0.854"}));
  EXPECT_TRUE(Unquoted("a step = 0.3 is not a p\n").empty());
  // a count of seeds ahead: the method's own, or the other's out of the same seeds
  EXPECT_TRUE(
      Unquoted("CLRVis ends ahead on 4 of 10 seeds, so DRLHP ends ahead on 6 of 10.\n").empty());
  EXPECT_EQ(Unquoted("CLRVis ends ahead on 6 of 10; DRLHP ends ahead on 4 of 9\n"),
            (std::vector<std::string>{"1: CLRVis ends ahead on 6 of 10",
                                      "1: DRLHP ends ahead on 4 of 9"}));
  // only the forms quoted: a lone number or a range in words is not a quote
  EXPECT_TRUE(Unquoted("M = 6, 53-55 a round, [0, 1] and 7 of 10 seeds.\n").empty());
}

TEST(QuotedNumbersTest, AnotherTextQuotesTheReadmesTables) {
  const std::string readme = "# R\n\n" + kBlock;
  auto u = UnquotedNumbersAgainst(
      "# Front\n\njoined -0.37 [-0.63, -0.11]; p = 0.35.\n"
      "but -426 ± 190\n",
      readme);
  ASSERT_TRUE(u.ok()) << u.status().ToString();
  ASSERT_EQ(u->size(), 1u);
  EXPECT_EQ((*u)[0].line, 4u);
  EXPECT_EQ((*u)[0].text, "-426 ± 190");
  EXPECT_FALSE(UnquotedNumbersAgainst("text", "no tables").ok());
  EXPECT_NE(UnquotedNumbersAgainst(readme, readme).status().message().find("of its own"),
            std::string::npos);
}

TEST(QuotedNumbersTest, AnUncheckedRegionSaysWhereItsNumbersComeFrom) {
  const std::string region =
      "<!-- clrvis unchecked: git show 93a14a7^:results/reacher/summary.csv -->\n"
      "issue 18: -2.61 ± 0.56\n<!-- /clrvis unchecked -->\n";
  EXPECT_TRUE(Unquoted(region, region).empty());
  EXPECT_EQ(Unquoted(region + "but -2.61 ± 0.56 here\n"),
            (std::vector<std::string>{"4: -2.61 ± 0.56"}));
  auto error = [](const std::string& readme) {
    auto u = UnquotedNumbers(readme);
    return u.ok() ? std::string("ok") : u.status().message();
  };
  EXPECT_NE(error("<!-- clrvis unchecked: -->\n1 ± 2\n<!-- /clrvis unchecked -->\n" + kBlock)
                .find("line 1: an unchecked region must say where its numbers come from"),
            std::string::npos);
  EXPECT_NE(error("<!-- clrvis unchecked: x -->\n1 ± 2\n" + kBlock).find("without its"),
            std::string::npos);
  EXPECT_NE(error("<!-- clrvis unchecked: x -->\n" + kBlock + "<!-- /clrvis unchecked -->\n")
                .find("across the generated tables"),
            std::string::npos);
  EXPECT_NE(error(kBlock + "<!-- /clrvis unchecked -->\n").find("without its beginning"),
            std::string::npos);
  EXPECT_NE(error("<!-- clrvis unchecked: x -->\n<!-- clrvis unchecked: y -->\n"
                  "<!-- /clrvis unchecked -->\n" +
                  kBlock)
                .find("one inside another"),
            std::string::npos);
  EXPECT_NE(error("no tables here, 1 ± 2\n").find("marker"), std::string::npos);
}

}  // namespace
}  // namespace clrvis::cli
