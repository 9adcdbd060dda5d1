#include "deploy/run/csv_table.h"

#include <algorithm>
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

}  // namespace clrvis::cli
