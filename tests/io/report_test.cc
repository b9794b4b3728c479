// `lcerl report` on synthetic run directories: the table's numbers, the rank-sum test, the charts.
#include "deploy/cli/report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/io/xml_check.h"

namespace lcerl {
namespace {

namespace fs = std::filesystem;

const char* kHeader =
    "counted_steps,total_env_steps,wall_seconds,rl_return_mean,rl_return_std,best_archive_return_mean,"
    "best_archive_return_std\n";

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteRun(const std::string& dir, const std::string& config, const std::string& curve_rows) {
  fs::create_directories(dir);
  std::ofstream(dir + "/config.pbtxt") << config;
  std::ofstream(dir + "/curve.csv") << kHeader << curve_rows;
}

int Report(std::vector<std::string> args) {
  args.insert(args.begin(), {"lcerl", "report"});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return RunReportCommand(static_cast<int>(argv.size()), argv.data());
}

class ReportTest : public testing::Test {
 protected:
  void SetUp() override {
    base_ = testing::TempDir() + "/lcerl_report_" + std::to_string(getpid());
    fs::remove_all(base_);
    const std::string td3 = "algorithm: TD3\ntask { name: \"Hopper-v4\" }\n";
    const std::string lcerl = "algorithm: LCERL\ntask { name: \"Hopper-v4\" }\n";
    WriteRun(base_ + "/runs/td3_s0", "seed: 0\n" + td3,
             "0,0,0.1,10,1,,\n5000,5000,1,100,5,,\n10000,10000,2,200,10,,\n");
    WriteRun(base_ + "/runs/td3_s1", "seed: 1\n" + td3,
             "0,0,0.1,20,1,,\n5000,5000,2,150,5,,\n10000,10000,4,300,10,,\n");
    // Final returns of LCERL: the better of RL actor and best archive actor: 800 (archive) and 900 (RL).
    WriteRun(base_ + "/runs/lcerl_s0", "seed: 0\n" + lcerl,
             "0,0,0.1,10,1,,\n5000,6000,1.5,100,5,400,20\n10000,15000,3,500,30,800,50\n");
    WriteRun(base_ + "/runs/lcerl_s1", "seed: 1\n" + lcerl,
             "0,0,0.1,12,1,,\n5000,7000,2.5,300,5,200,20\n10000,17000,5,900,30,700,50\n");
    WriteRun(base_ + "/runs/walker/ablation",
             "seed: 3\nalgorithm: LCERL\ntask { name: \"Walker2d-v4\" }\nlcerl { late_start: false }\n",
             "0,0,0.5,1,0,,\n10000,12000,7,42,3,41,2\n");
  }
  std::string base_;
};

TEST_F(ReportTest, TableNumbersRankSumAndCharts) {
  const std::string r = base_ + "/runs/";
  const std::string out = base_ + "/report";
  ASSERT_EQ(Report({r + "td3_s0", r + "td3_s1", r + "lcerl_s0", r + "lcerl_s1", r + "walker/ablation", "--out", out}), 0);
  const std::string md = Slurp(out + "/report.md");
  // TD3: finals 200, 300 -> 250 +- 70.7 (sample std); env steps 10000; wall (2 + 4) / 2.
  EXPECT_NE(md.find("| Hopper-v4 | TD3 | PAPER_LITERAL | 2 | 10000 | 250.0 ± 70.7 | 250.0 ± 70.7 | 10000 | 3 |\n"),
            std::string::npos)
      << md;
  // LCERL: finals max(500, 800) = 800 and max(900, 700) = 900; RL actor 500, 900; env steps (15000 + 17000) / 2.
  EXPECT_NE(md.find("| Hopper-v4 | LCERL | PAPER_LITERAL | 2 | 10000 | 850.0 ± 70.7 | 700.0 ± 282.8 | 16000 | 4 |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| Walker2d-v4 | LCERL (no late start) | PAPER_LITERAL | 1 | 10000 | 42.0 | 42.0 | 12000 | 7 |\n"),
            std::string::npos)
      << md;
  // LCERL {800, 900} vs TD3 {200, 300}: ranks 3, 4, W = 7, U = 4 (of 4); exact p = 2 * P(U >= 4) = 2/6.
  EXPECT_NE(md.find("| Hopper-v4 | LCERL | TD3 | 2 | 2 | 7 | 4 | 0.3333 | exact |\n"), std::string::npos) << md;
  EXPECT_EQ(md.find("| Walker2d-v4 | LCERL (no late start) | "), md.find("| Walker2d-v4 | LCERL (no late start) | PAPER"));

  for (const char* task : {"Hopper-v4", "Walker2d-v4"}) {
    const std::string file = std::string("curves_") + task + ".svg";
    EXPECT_NE(md.find("](" + file + ")"), std::string::npos);
    const std::string svg = Slurp(out + "/" + file);
    ASSERT_EQ(testing_support::XmlProblem(svg), "") << file;
  }
  const std::string hopper = Slurp(out + "/curves_Hopper-v4.svg");
  EXPECT_NE(hopper.find("data-label=\"LCERL (2 seeds)\""), std::string::npos);
  EXPECT_NE(hopper.find("data-label=\"TD3 (2 seeds)\""), std::string::npos);
  const std::vector<std::string> names = testing_support::XmlElementNames(hopper);
  EXPECT_EQ(std::count(names.begin(), names.end(), "polygon"), 2);  // a std band per algorithm
}

TEST_F(ReportTest, AParentDirectoryFindsEveryRunOnce) {
  const std::string out = base_ + "/report2";
  ASSERT_EQ(Report({base_ + "/runs", base_ + "/runs/td3_s0", "--out=" + out}), 0);
  const std::string md = Slurp(out + "/report.md");
  EXPECT_NE(md.find("5 runs in 3 groups"), std::string::npos) << md;
}

TEST_F(ReportTest, BadInputsAreUsageErrors) {
  EXPECT_EQ(Report({}), 2);
  EXPECT_EQ(Report({base_ + "/nonexistent"}), 2);
  EXPECT_EQ(Report({base_ + "/runs/td3_s0", "--bogus"}), 2);
  WriteRun(base_ + "/bad", "algorithm: TD3\n", "0,0,zero,1,1,,\n");
  EXPECT_EQ(Report({base_ + "/bad", "--out", base_ + "/report3"}), 2);
  EXPECT_FALSE(fs::exists(base_ + "/report3/report.md"));
  EXPECT_EQ(Report({"--help"}), 0);
}

}  // namespace
}  // namespace lcerl
