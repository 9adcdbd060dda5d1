#include "deploy/run/csv_table.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/files.h"

namespace clrvis::cli {

namespace {

CsvTable SplitCsv(std::istream& in) {
  CsvTable rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::stringstream s(line);
    for (std::string field; std::getline(s, field, ',');) row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

CsvTable ReadCsv(const std::string& path) {
  std::ifstream in(path);
  return SplitCsv(in);
}

StatusOr<CsvTable> ReadCsvWithHeader(const std::string& path, const std::string& header,
                                     size_t max_bytes) {
  CLRVIS_ASSIGN_OR_RETURN(const std::string text, ReadFileUpTo(path, max_bytes));
  std::istringstream in(text);
  CsvTable table = SplitCsv(in);
  CLRVIS_RETURN_IF_ERROR(CheckCsvHeader(table, path, header));
  return table;
}

int CsvColumn(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

Status CheckCsvHeader(const CsvTable& table, const std::string& path, const std::string& header) {
  std::string got;
  if (!table.empty()) {
    for (const std::string& f : table[0]) got += (got.empty() ? "" : ",") + f;
  }
  if (got == header) return Status::Ok();
  return InvalidArgument(path + ":1: expected the header " + header);
}

bool ParseCsvNumber(const std::string& text, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

}  // namespace clrvis::cli
