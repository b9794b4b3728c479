#include "common/util/text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

namespace lcerl {
namespace {

TEST(NumberTextTest, ShortestTextThatReadsBackAsTheSameValue) {
  EXPECT_EQ(NumberText(1.0000001), "1.0000001");
  EXPECT_EQ(NumberText(0.1), "0.1");
  EXPECT_EQ(NumberText(1e30), "1e+30");
  EXPECT_EQ(NumberText(-2.5), "-2.5");
  EXPECT_EQ(NumberText(3), "3");
  EXPECT_EQ(NumberText(std::nan("")), "nan");
  EXPECT_EQ(NumberText(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(NumberText(-std::numeric_limits<double>::infinity()), "-inf");
  for (double v : {0.3, 1.0 / 3.0, 6.02214076e23, std::numeric_limits<double>::max()})
    EXPECT_EQ(std::stod(NumberText(v)), v) << NumberText(v);
}

TEST(FormatDurationTest, HoursMinutesSecondsAndNoNegativeTimes) {
  EXPECT_EQ(FormatDuration(0), "0h00m00s");
  EXPECT_EQ(FormatDuration(3723.9), "1h02m03s");
  EXPECT_EQ(FormatDuration(100 * 3600), "100h00m00s");
  EXPECT_EQ(FormatDuration(-5), "0h00m00s");
}

TEST(TextFileTest, WrittenWholeAndReadBackOrNotFoundNamingThePath) {
  const std::string path = (std::filesystem::temp_directory_path() / "lcerl_text_test.txt").string();
  ASSERT_TRUE(WriteTextFileAtomically(path, "a\nb\n").ok());
  StatusOr<std::string> text = ReadTextFile(path);
  ASSERT_TRUE(text.ok()) << text.status().ToString();
  EXPECT_EQ(*text, "a\nb\n");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::filesystem::remove(path);
  StatusOr<std::string> gone = ReadTextFile(path);
  EXPECT_EQ(gone.status().code(), Status::Code::kNotFound);
  EXPECT_NE(gone.status().message().find(path), std::string::npos);
}

}  // namespace
}  // namespace lcerl
