#include "deploy/run/csv_table.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace clrvis::cli {

CsvTable ReadCsv(const std::string& path) {
  CsvTable rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::stringstream s(line);
    for (std::string field; std::getline(s, field, ',');) row.push_back(field);
    rows.push_back(row);
  }
  return rows;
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
