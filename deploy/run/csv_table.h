// The run's CSV files (learner/run_logs.h, the embedder's maps) as rows of fields: what
// `clrvis experiment` and the dashboard read back. Comma-separated, a header row first, no
// quoting (the run's files have none).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis::cli {

using CsvTable = std::vector<std::vector<std::string>>;

// Every row of the file (the header first); none if it cannot be read.
CsvTable ReadCsv(const std::string& path);
// The index of the column `name` in `header`, or -1.
int CsvColumn(const std::vector<std::string>& header, const std::string& name);

// For files read back strictly (`clrvis tables`): OK when the table's first row is `header`
// (comma-joined), else "PATH:1: expected the header HEADER"; and whether the whole of `text` is
// a number (strtod's: "nan" and "inf" are, "" and "1x" are not).
Status CheckCsvHeader(const CsvTable& table, const std::string& path, const std::string& header);
bool ParseCsvNumber(const std::string& text, double* out);
// The table of `path`, split as ReadCsv does, read back strictly: at most `max_bytes` of it (an
// error names a larger file, or one that cannot be read) and its first row `header`.
StatusOr<CsvTable> ReadCsvWithHeader(const std::string& path, const std::string& header,
                                     size_t max_bytes = size_t{64} << 20);

}  // namespace clrvis::cli
