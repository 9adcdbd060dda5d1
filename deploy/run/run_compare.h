// Comparing two run folders by what their runs computed: the files a repeated run must give
// byte for byte (curve.csv, metrics.csv, comparisons.log, learner.ckpt, embedder.ckpt,
// maps/round_NNN.csv), never the wall-clock files (curve_wall.csv, metrics_wall.csv), logs,
// statuses or the session file. The first difference is named by file and line (text files)
// or byte (binary ones), with both sides.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace clrvis::cli {

// The computed files of the run in `dir` that exist, as paths relative to it, in order.
std::vector<std::string> ComputedFiles(const std::string& dir);

struct RunDifference {
  std::string file;   // relative to the folders
  std::string where;  // "line 17", "byte 4096", "only in A", ...
  std::string a, b;   // the line (or a few bytes, in hex) on each side
  std::string Describe() const;
};

// The first difference between the runs in `a` and `b`; none if every computed file of either
// is in both, byte for byte. `compared` (optional) gets the files compared.
std::optional<RunDifference> FirstDifference(const std::string& a, const std::string& b,
                                             std::vector<std::string>* compared = nullptr);

}  // namespace clrvis::cli
