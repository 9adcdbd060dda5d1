// The run's CSV files read back: strictly, a file's size is checked before it is read and its
// header before its rows are used.
#include "deploy/run/csv_table.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace clrvis::cli {
namespace {

TEST(CsvTableTest, AStrictReadChecksTheSizeThenTheHeader) {
  const std::string path = ::testing::TempDir() + "/csv_table_" + std::to_string(getpid()) + ".csv";
  std::ofstream(path) << "a,b\n1,2\n3,\n";
  auto table = ReadCsvWithHeader(path, "a,b");
  ASSERT_TRUE(table.ok()) << table.status().ToString();
  EXPECT_EQ(*table, ReadCsv(path));  // split as ReadCsv splits it
  EXPECT_EQ(table->size(), 3u);
  EXPECT_NE(ReadCsvWithHeader(path, "a,c").status().message().find(":1: expected the header a,c"),
            std::string::npos);
  // larger than the limit: refused unread, the error saying how large
  EXPECT_NE(ReadCsvWithHeader(path, "a,b", 4).status().message().find("more than 4"),
            std::string::npos);
  EXPECT_FALSE(ReadCsvWithHeader(path + ".none", "a,b").ok());
  ::unlink(path.c_str());
}

}  // namespace
}  // namespace clrvis::cli
