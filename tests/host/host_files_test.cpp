// host/common's CSV and JSON writers, checked by reading the files back with independent
// parsers: strtod for the CSV cells (bit-exact round trip), the JSON grammar (nlohmann's
// parser, and Python's json module in walk_cli_test) for the JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "host/common/csv_writer.hpp"
#include "host/common/json_file.hpp"

namespace walkreach::host {
namespace {

std::string temp_path(const char* name) {
  return std::string(::testing::TempDir()) + "/walkreach_" + std::to_string(::getpid()) + "_" + name;
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  return cells;
}

TEST(CsvWriter, doubles_read_back_bit_exact) {
  const std::string path = temp_path("roundtrip.csv");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> values = {0.1, 1.0 / 3.0, -2.0 / 7.0, 1e-300, 6.02214076e23, std::nextafter(1.0, 2.0),
                                std::numeric_limits<double>::min(), std::numeric_limits<double>::max(), -0.0};
  for (int i = 0; i < 1000; ++i) values.push_back(u(rng) * std::pow(10.0, (i % 40) - 20));
  {
    CsvWriter csv(path, {"i", "value"});
    for (std::size_t i = 0; i < values.size(); ++i) csv.cell(static_cast<int>(i)).cell(values[i]).end_row();
  }
  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), values.size() + 1);
  EXPECT_EQ(lines[0], "i,value");
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto cells = split(lines[i + 1]);
    ASSERT_EQ(cells.size(), 2u);
    EXPECT_EQ(std::atoi(cells[0].c_str()), static_cast<int>(i));
    const double back = std::strtod(cells[1].c_str(), nullptr);
    EXPECT_EQ(std::memcmp(&back, &values[i], sizeof back), 0) << cells[1];  // same bits, -0.0 included
  }
  std::remove(path.c_str());
}

TEST(CsvWriter, preamble_comments_come_before_the_header) {
  const std::string path = temp_path("preamble.csv");
  {
    CsvWriter csv(path, {"t", "x"}, {"names,a,b", "parents,-1,0"});
    csv.cells({0.5, 2.0}).end_row();
  }
  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "# names,a,b");
  EXPECT_EQ(lines[1], "# parents,-1,0");
  EXPECT_EQ(lines[2], "t,x");
  EXPECT_EQ(lines[3], "0.5,2");
  std::remove(path.c_str());
}

TEST(CsvWriter, a_row_that_does_not_match_the_header_is_refused) {
  const std::string path = temp_path("short.csv");
  CsvWriter csv(path, {"a", "b", "c"});
  csv.cells({1.0, 2.0});
  EXPECT_THROW(csv.end_row(), std::runtime_error);
  EXPECT_THROW(csv.cell("x,y"), std::runtime_error);  // would shift every later column
  std::remove(path.c_str());
}

TEST(CsvWriter, close_makes_every_row_readable_and_later_writes_are_refused) {
  const std::string path = temp_path("close.csv");
  CsvWriter csv(path, {"a"});
  for (int i = 0; i < 3; ++i) csv.cell(i).end_row();
  csv.close();  // another program reads the file now, while the writer still exists
  EXPECT_EQ(lines_of(path), (std::vector<std::string>{"a", "0", "1", "2"}));
  EXPECT_THROW(csv.cell(1.0), std::runtime_error);
  EXPECT_THROW(csv.end_row(), std::runtime_error);
  std::remove(path.c_str());
}

TEST(CsvWriter, an_unwritable_path_names_the_file) {
  try {
    CsvWriter csv("/nonexistent-dir/x.csv", {"a"});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.csv"), std::string::npos) << e.what();
  }
}

TEST(JsonFile, non_finite_numbers_are_null_and_strings_are_escaped) {
  const std::string path = temp_path("doc.json");
  Json doc;
  doc["nan"] = std::numeric_limits<double>::quiet_NaN();
  doc["inf"] = -std::numeric_limits<double>::infinity();
  doc["not_measured"] = number_or_null(1.5, false);
  doc["measured"] = number_or_null(0.1);
  doc["text"] = "quote \" backslash \\ newline \n tab \t";
  doc["third"] = 1.0 / 3.0;
  write_json(path, doc);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"nan\": null"), std::string::npos) << text;
  EXPECT_NE(text.find("\"inf\": null"), std::string::npos) << text;
  const Json back = read_json(path);
  EXPECT_TRUE(back["nan"].is_null());
  EXPECT_TRUE(back["inf"].is_null());
  EXPECT_TRUE(back["not_measured"].is_null());
  EXPECT_EQ(back["measured"].get<double>(), 0.1);
  EXPECT_EQ(back["text"].get<std::string>(), doc["text"].get<std::string>());
  EXPECT_EQ(back["third"].get<double>(), 1.0 / 3.0);  // round trip exact
  // keys keep the order they were written in
  std::vector<std::string> keys;
  for (auto it = back.begin(); it != back.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"nan", "inf", "not_measured", "measured", "text", "third"}));
  std::remove(path.c_str());
}

TEST(JsonFile, a_file_that_is_not_json_names_the_file) {
  const std::string path = temp_path("broken.json");
  { std::ofstream(path) << "{\"a\": nan}"; }  // what a hand-written printf of NaN produced
  try {
    read_json(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace walkreach::host
