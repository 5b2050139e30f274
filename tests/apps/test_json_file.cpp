// The summary writer: non-finite numbers survive as strings, NaN is refused with its location,
// and a reader never sees a half-written file.
#include "apps/output/json_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace bearingsim::output {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class JsonFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("bearingsim_json_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void expect_nan_error_at(const json& value, const std::string& where) {
  try {
    (void)with_finite_numbers(value);
    ADD_FAILURE() << "NaN was accepted, expected an error at " << where;
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
  }
}

TEST(JsonText, InfinitiesBecomeStringsEverywhere) {
  const json in = {{"limit", kInf},
                   {"floor", -kInf},
                   {"nested", {{"list", {1.5, kInf, -kInf, 0}}}},
                   {"plain", {{"n", 3}, {"s", "inf is a word"}, {"b", true}, {"z", nullptr}}}};
  const json out = with_finite_numbers(in);
  EXPECT_EQ(out["limit"], "inf");
  EXPECT_EQ(out["floor"], "-inf");
  EXPECT_EQ(out["nested"]["list"], json({1.5, "inf", "-inf", 0}));
  EXPECT_EQ(out["plain"], in["plain"]);  // untouched, types included
  EXPECT_TRUE(out["plain"]["n"].is_number_integer());

  const std::string text = to_json_text(in, -1);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_NE(text.find("\"limit\":\"inf\""), std::string::npos) << text;
  EXPECT_NE(text.find("[1.5,\"inf\",\"-inf\",0]"), std::string::npos) << text;
  // Plain nlohmann would have written null for the infinities; only the real null remains.
  std::size_t nulls = 0;
  for (std::size_t at = text.find("null"); at != std::string::npos; at = text.find("null", at + 1))
    ++nulls;
  EXPECT_EQ(nulls, 1u) << text;
  EXPECT_EQ(json::parse(text), out);
}

TEST(JsonText, NaNIsRefusedWithItsPath) {
  expect_nan_error_at(json{{"summary", {{"torque", {1.0, 2.0, kNaN}}}}}, "/summary/torque/2");
  expect_nan_error_at(json{{"a/b", kNaN}}, "/a~1b");  // JSON pointer escaping
  expect_nan_error_at(json(kNaN), "the root");
  EXPECT_THROW(to_json_text(json{{"x", {{"y", kNaN}}}}), std::domain_error);
}

TEST(JsonText, InvalidUtf8IsAnError) {
  EXPECT_THROW(to_json_text(json{{"s", std::string("\xff\xfe")}}), json::type_error);
  EXPECT_EQ(to_json_text(json{{"s", "µm"}}, -1), "{\"s\":\"µm\"}\n");  // not \u-escaped
}

TEST_F(JsonFileTest, WritesReplacesAndLeavesNoTemporaries) {
  const fs::path path = dir_ / "summary.json";
  write_json_atomically(path, json{{"status", "running"}, {"t", kInf}});
  EXPECT_EQ(json::parse(slurp(path)), (json{{"status", "running"}, {"t", "inf"}}));
  write_json_atomically(path, json{{"status", "complete"}, {"frames", 12}});
  EXPECT_EQ(json::parse(slurp(path)), (json{{"status", "complete"}, {"frames", 12}}));
  EXPECT_EQ(slurp(path), to_json_text(json{{"status", "complete"}, {"frames", 12}}));
  EXPECT_EQ(entries(), std::vector<std::string>{"summary.json"});

  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);  // not mkstemp's 0600
}

TEST_F(JsonFileTest, NaNLeavesTheOldFileAlone) {
  const fs::path path = dir_ / "summary.json";
  write_json_atomically(path, json{{"status", "running"}});
  const std::string before = slurp(path);
  EXPECT_THROW(write_json_atomically(path, json{{"load", {1.0, kNaN}}}), std::domain_error);
  EXPECT_EQ(slurp(path), before);
  EXPECT_EQ(entries(), std::vector<std::string>{"summary.json"});
}

TEST_F(JsonFileTest, MissingFolderIsReportedWithThePath) {
  const fs::path path = dir_ / "no" / "such" / "summary.json";
  try {
    write_json_atomically(path, json{{"a", 1}});
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(JsonFileTest, ReadersNeverSeeAPartialFile) {
  // Two large documents written alternately while another thread keeps reading: with a plain
  // truncate-and-write, the reader would catch an empty or cut file within a few rounds.
  const fs::path path = dir_ / "summary.json";
  json a, b;
  a["which"] = "a";
  b["which"] = "b";
  for (int i = 0; i < 20000; ++i) {
    a["values"].push_back(i * 0.5);
    b["values"].push_back(-i);
  }
  write_json_atomically(path, a);
  std::atomic<bool> done{false};
  std::atomic<int> reads{0}, bad{0};
  std::thread reader([&] {
    while (!done.load()) {
      const std::string text = slurp(path);
      const json j = json::parse(text, nullptr, false);
      if (j.is_discarded() || !(j == a || j == b)) ++bad;
      ++reads;
    }
  });
  for (int round = 0; round < 40; ++round) write_json_atomically(path, round % 2 ? a : b);
  done = true;
  reader.join();
  EXPECT_GT(reads.load(), 0);
  EXPECT_EQ(bad.load(), 0) << "of " << reads.load() << " reads";
  EXPECT_EQ(entries(), std::vector<std::string>{"summary.json"});
}

}  // namespace
}  // namespace bearingsim::output
