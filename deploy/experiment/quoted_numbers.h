// The numbers a README's prose quotes from its generated tables (results_tables.h): every
// "mean ± s.e.", every "value [low, high]", every "p = 0.35" and every "CLRVis ends ahead on 8
// of 10" written outside the block between the tables' markers must be one of the block's (a p:
// a cell of a column whose heading has the word p; a count: of a "seeds CLRVis (or DRLHP) ends
// ahead" column, the other method's count taken from the same seeds), at the prose's rounding
// (-0.37 [-0.63, -0.11] quotes -0.367 [-0.634, -0.107]; a bound, "<= 30" or "> 900", only the same
// bound), so no sentence can drift from its data. A region whose numbers come from elsewhere says
// so and where from:
//   <!-- clrvis unchecked: from results/human_time/ENV/table.csv -->
//   ...
//   <!-- /clrvis unchecked -->
// Pure functions.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis::cli {

struct UnquotedNumber {
  size_t line = 0;   // 1-based, in the README
  std::string text;  // as the prose writes it: "-88 ± 21", "0.24 [-0.70, 1.36]", "p = 0.35"
};

// The prose's numbers of those forms that are in no generated table, in the README's order;
// an error when the tables' markers or an unchecked region's are missing, unclosed or nested, or
// an unchecked region gives no reason.
StatusOr<std::vector<UnquotedNumber>> UnquotedNumbers(const std::string& readme);
// The same for a text without tables of its own (the repository's README.md), every line of it
// prose but its unchecked regions, against the tables of `readme`.
StatusOr<std::vector<UnquotedNumber>> UnquotedNumbersAgainst(const std::string& text,
                                                             const std::string& readme);

}  // namespace clrvis::cli
