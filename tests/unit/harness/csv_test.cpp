#include "harness/io/csv.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace pta::harness {
namespace {

std::string written(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::path(::testing::TempDir()) / name).string();
  std::ofstream(path) << text;
  return path;
}

const auto only_t_and_z = [](const std::string& header) { return header == "t_s" || header == "z_m"; };

// A recording's other columns (signals.csv has 14) are checked cell by cell but not stored: an hour at 1 kHz is
// 29 MB a column.
TEST(Csv, AColumnNotKeptIsCheckedButNotStored) {
  const CsvTable table =
      read_csv(written("kept.csv", "t_s,y_d_m,z_m\n0.001,0.018,0.0181\n0.002,0.019,0.0182\n"), only_t_and_z);
  EXPECT_EQ(table.rows, 2u);
  EXPECT_EQ(table.values("z_m"), (std::vector<double>{0.0181, 0.0182}));
  EXPECT_TRUE(table.columns[1].empty());
  try {
    (void)table.values("y_d_m");
    FAIL() << "a column not kept gave values";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("column 'y_d_m' was not kept"), std::string::npos) << e.what();
  }
  const std::string bad = written("bad.csv", "t_s,y_d_m,z_m\n0.001,0.018,0.0181\n0.002,oops,0.0182\n");
  try {
    (void)read_csv(bad, only_t_and_z);
    FAIL() << "a bad cell in a column not kept was read";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), bad + ":3: column 'y_d_m': 'oops' is not a finite number");
  }
}

} // namespace
} // namespace pta::harness
