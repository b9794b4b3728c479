// `lcerl report` on synthetic run directories: the table's numbers, the rank-sum test, the charts.
#include "deploy/cli/report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/xml_check.h"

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

// Two generations as the runners write them (coordinator/run_records.cc), the second with a null fitness.
const char* kGenerations =
    "{\"generation\":0,\"counted_steps\":1000,\"total_env_steps\":1000,\"counted_steps_end\":1500,"
    "\"total_env_steps_end\":1800,\"f_before\":120.5,\"children\":[{\"id\":0,\"operator\":\"dopm\","
    "\"sigma_rounds\":1,\"winner\":\"plus\",\"rounds\":[{\"sigma\":0.01,\"alpha\":1,\"f_plus\":130,"
    "\"f_minus\":90}],\"fitness\":130},{\"id\":1,\"operator\":\"sgd\",\"fitness\":110},{\"id\":2,"
    "\"operator\":\"dopm\",\"sigma_rounds\":2,\"winner\":\"minus\",\"rounds\":[],\"fitness\":125}],"
    "\"archive\":[{\"id\":0,\"fitness\":130,\"cluster\":0},{\"id\":2,\"fitness\":125,\"cluster\":1}],"
    "\"evicted\":[],\"archive_elites\":[0],\"elites\":[0],\"elite_returns\":[131],\"elite_steps\":[500]}\n"
    "{\"generation\":1,\"counted_steps\":2000,\"total_env_steps\":2500,\"counted_steps_end\":2500,"
    "\"total_env_steps_end\":3100,\"f_before\":200,\"children\":[{\"id\":3,\"operator\":\"dopm\","
    "\"fitness\":null},{\"id\":4,\"operator\":\"sgd\",\"fitness\":210}],\"archive\":[{\"id\":0,"
    "\"fitness\":130},{\"id\":4,\"fitness\":210}],\"evicted\":[2],\"archive_elites\":[4],\"elites\":[4],"
    "\"elite_returns\":[205],\"elite_steps\":[500]}\n";

size_t Count(const std::string& haystack, const std::string& needle) {
  size_t n = 0;
  for (size_t at = haystack.find(needle); at != std::string::npos; at = haystack.find(needle, at + 1)) ++n;
  return n;
}

TEST_F(ReportTest, FitnessPerGenerationChartHasOneSeriesPerOperator) {
  std::ofstream(base_ + "/runs/lcerl_s0/generations.jsonl") << kGenerations;
  std::ofstream(base_ + "/runs/td3_s0/generations.jsonl");  // TD3: an empty file, no chart
  const std::string out = base_ + "/report_fitness";
  ASSERT_EQ(Report({base_ + "/runs", "--out", out}), 0);
  const std::string file = "fitness_Hopper-v4_LCERL_seed0.svg";
  const std::string md = Slurp(out + "/report.md");
  EXPECT_NE(md.find("## Fitness per generation"), std::string::npos) << md;
  EXPECT_NE(md.find("](" + file + ")"), std::string::npos) << md;
  EXPECT_EQ(Count(md, "](fitness_"), 1u) << "only the run with generations gets a chart";

  const std::string svg = Slurp(out + "/" + file);
  ASSERT_EQ(testing_support::XmlProblem(svg), "") << svg;
  // f_before, one point series per operator, the archive's best.
  EXPECT_EQ(Count(svg, "<g class=\"series\""), 4u) << svg;
  for (const char* label : {"RL actor (f_before)", "DOPM children", "SGD children", "best in archive"})
    EXPECT_EQ(Count(svg, std::string("data-label=\"") + label + "\""), 1u) << label;
  // Points: 2 + 1 DOPM children with a fitness (the null is left out) and 2 SGD children.
  const size_t dopm = svg.find("data-label=\"DOPM children\""), sgd = svg.find("data-label=\"SGD children\"");
  const size_t after_sgd = svg.find("</g>", sgd);
  EXPECT_EQ(Count(svg.substr(dopm, sgd - dopm), "<circle class=\"point\""), 2u);
  EXPECT_EQ(Count(svg.substr(sgd, after_sgd - sgd), "<circle class=\"point\""), 2u);
  // The two lines: f_before and the archive's best (130, then 210), two points each.
  const std::vector<std::string> names = testing_support::XmlElementNames(svg);
  EXPECT_EQ(std::count(names.begin(), names.end(), "polyline"), 2);
  EXPECT_NE(svg.find(">generation</text>"), std::string::npos);
  EXPECT_EQ(svg.find(">0.5</text>"), std::string::npos) << "generation ticks are whole numbers";

  const std::string without = base_ + "/report_no_fitness";
  ASSERT_EQ(Report({base_ + "/runs", "--out", without, "--no-fitness-charts"}), 0);
  EXPECT_FALSE(fs::exists(without + "/" + file));
  EXPECT_EQ(Slurp(without + "/report.md").find("## Fitness per generation"), std::string::npos);
}

TEST_F(ReportTest, BrokenGenerationsAreUsageErrorsButAnUnfinishedLastLineIsNot) {
  const std::string run = base_ + "/runs/lcerl_s0";
  const std::string first_line = std::string(kGenerations).substr(0, std::string(kGenerations).find('\n') + 1);
  std::ofstream(run + "/generations.jsonl") << first_line << "{\"generation\":1,\"f_be";  // being written
  ASSERT_EQ(Report({run, "--out", base_ + "/report_partial"}), 0);
  EXPECT_TRUE(fs::exists(base_ + "/report_partial/fitness_Hopper-v4_LCERL_seed0.svg"));

  std::ofstream(run + "/generations.jsonl") << first_line << "{\"generation\":1,\"children\":[]}\n";
  testing::internal::CaptureStderr();
  EXPECT_EQ(Report({run, "--out", base_ + "/report_broken"}), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("generations.jsonl:2: no counted_steps"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(base_ + "/report_broken/report.md"));
}

TEST_F(ReportTest, AParentDirectoryFindsEveryRunOnce) {
  const std::string out = base_ + "/report2";
  ASSERT_EQ(Report({base_ + "/runs", base_ + "/runs/td3_s0", "--out=" + out}), 0);
  const std::string md = Slurp(out + "/report.md");
  EXPECT_NE(md.find("5 runs in 3 groups"), std::string::npos) << md;
}

// metrics/<role>.csv as MetricsWriter writes it: the learner's tags at two evaluations.
void WriteLearnerMetrics(const std::string& run_dir, const std::string& role, double q5000, double q10000,
                         double loss5000, double loss10000) {
  fs::create_directories(run_dir + "/metrics");
  std::ofstream(run_dir + "/metrics/" + role + ".csv")
      << "wall_time,step,tag,value\n"
      << "1,5000,eval/rl_return,100\n1,5000,learner/updates,4000\n"
      << "1,5000,learner/critic_loss," << loss5000 << "\n1,5000,learner/mean_q," << q5000 << "\n"
      << "2,10000,learner/critic_loss," << loss10000 << "\n2,10000,learner/mean_q," << q10000 << "\n";
}

TEST_F(ReportTest, MeanQAndCriticLossChartsFromTheRunsMetrics) {
  // TD3's two seeds kept metrics (as the embedded trainer names them); of LCERL's, only seed 1 (as the service).
  WriteLearnerMetrics(base_ + "/runs/td3_s0", "trainer", 10, 30, 2, 4);
  WriteLearnerMetrics(base_ + "/runs/td3_s1", "trainer", 20, 50, 4, 8);
  WriteLearnerMetrics(base_ + "/runs/lcerl_s1", "learner", 15, 60, 1, 3);
  const std::string out = base_ + "/report_critic";
  ASSERT_EQ(Report({base_ + "/runs", "--out", out}), 0);
  const std::string md = Slurp(out + "/report.md");
  EXPECT_NE(md.find("## Critic over the run (the paper's Fig. 9)"), std::string::npos) << md;
  EXPECT_NE(md.find("](mean_q_Hopper-v4.svg)"), std::string::npos);
  EXPECT_NE(md.find("](critic_loss_Hopper-v4.svg)"), std::string::npos);
  EXPECT_EQ(md.find("mean_q_Walker2d-v4.svg"), std::string::npos) << "Walker2d's run kept no metrics";
  EXPECT_FALSE(fs::exists(out + "/mean_q_Walker2d-v4.svg"));

  const std::string q = Slurp(out + "/mean_q_Hopper-v4.svg");
  ASSERT_EQ(testing_support::XmlProblem(q), "") << q;
  EXPECT_NE(q.find("data-label=\"TD3 (2 seeds)\""), std::string::npos);
  EXPECT_NE(q.find("data-label=\"LCERL (1 seed)\""), std::string::npos) << "counts the seeds that kept metrics";
  EXPECT_NE(q.find(">mean Q1(s, π(s)) (return units)</text>"), std::string::npos);
  // TD3's mean over seeds: 15 at 5k and 40 at 10k, with a band (2 seeds); LCERL's single seed: no band.
  const std::vector<std::string> names = testing_support::XmlElementNames(q);
  EXPECT_EQ(std::count(names.begin(), names.end(), "polyline"), 2);
  EXPECT_EQ(std::count(names.begin(), names.end(), "polygon"), 1);
  const std::string loss = Slurp(out + "/critic_loss_Hopper-v4.svg");
  ASSERT_EQ(testing_support::XmlProblem(loss), "") << loss;
  EXPECT_NE(loss.find("Hopper-v4: critic loss at each evaluation"), std::string::npos);

  // report.html holds every chart inline: it opens alone, without the SVG files beside it.
  const std::string html = Slurp(out + "/report.html");
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  EXPECT_EQ(Count(html, "<svg "), 2u /* curves */ + 2u /* Hopper's Q and loss */);
  EXPECT_NE(html.find("data-label=\"LCERL (1 seed)\""), std::string::npos);
}

TEST_F(ReportTest, AMalformedMetricsFileIsAUsageErrorNamingIt) {
  fs::create_directories(base_ + "/runs/td3_s0/metrics");
  std::ofstream(base_ + "/runs/td3_s0/metrics/trainer.csv") << "wall_time,step,tag,value\n1,5000,learner/mean_q,x\n";
  testing::internal::CaptureStderr();
  EXPECT_EQ(Report({base_ + "/runs/td3_s0", "--out", base_ + "/report_bad_metrics"}), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("metrics/trainer.csv: line 2: value is not a number"), std::string::npos) << err;
}

// states.csv as `lcerl eval --record-states` writes it (header and the columns the report reads), n steps
// around (cx, cy).
void WriteStates(const std::string& run_dir, int n, double cx, double cy) {
  std::ofstream out(run_dir + "/states.csv");
  out << "episode,step,reward,terminated,truncated,x_position,obs_0,obs_1,obs_2,action_0\n";
  for (int k = 0; k < n; ++k)
    out << "0," << k << ",1,0,0,0," << cx + 0.01 * (k % 7) << "," << cy - 0.01 * (k % 5) << ",9,0.5\n";
}

TEST_F(ReportTest, KdeDimsDrawVisitedStatesPerArmFromStatesCsv) {
  WriteStates(base_ + "/runs/td3_s0", 200, 0, 0);
  WriteStates(base_ + "/runs/td3_s1", 100, 0.1, 0.1);
  WriteStates(base_ + "/runs/lcerl_s0", 300, 2, -1);
  const std::string out = base_ + "/report_kde";
  ASSERT_EQ(Report({base_ + "/runs", "--out", out, "--kde-dims", "0,1"}), 0);
  const std::string md = Slurp(out + "/report.md");
  EXPECT_NE(md.find("## Visited states (the paper's Fig. 10)"), std::string::npos) << md;
  EXPECT_NE(md.find("Hopper-v4, TD3: visited states (obs 0 vs obs 1), 300 states from 2 seeds](kde_Hopper-v4_TD3.svg)"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("300 states from 1 seed](kde_Hopper-v4_LCERL.svg)"), std::string::npos) << md;
  size_t maps = 0;
  for (const auto& entry : fs::directory_iterator(out)) maps += entry.path().filename().string().rfind("kde_", 0) == 0;
  EXPECT_EQ(maps, 2u) << "TD3 and LCERL on Hopper; the Walker2d run recorded no states";
  const std::string svg = Slurp(out + "/kde_Hopper-v4_TD3.svg");
  ASSERT_EQ(testing_support::XmlProblem(svg), "") << svg;
  EXPECT_NE(Slurp(out + "/report.html").find("Visited states"), std::string::npos);

  // Without --kde-dims no state is read and no map drawn.
  ASSERT_EQ(Report({base_ + "/runs", "--out", base_ + "/report_no_kde"}), 0);
  EXPECT_FALSE(fs::exists(base_ + "/report_no_kde/kde_Hopper-v4_TD3.svg"));
  for (const char* bad : {"0", "0,0", "a,b", "1,-2", "0,1,2"})
    EXPECT_EQ(Report({base_ + "/runs", "--out", base_ + "/report_bad_kde", "--kde-dims", bad}), 2) << bad;
  testing::internal::CaptureStderr();
  EXPECT_EQ(Report({base_ + "/runs", "--out", base_ + "/report_bad_kde", "--kde-dims", "0,5"}), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("states.csv: no column obs_5"), std::string::npos) << err;
}

TEST_F(ReportTest, MemgRunsTestCostIsDrawnPerArm) {
  const std::string td3 = "algorithm: TD3\ntask { name: \"MEMG-v0\" }\n";
  for (int seed = 0; seed < 2; ++seed) {
    const std::string run = base_ + "/memg/td3_s" + std::to_string(seed);
    WriteRun(run, "seed: " + std::to_string(seed) + "\n" + td3, "0,0,0.1,-900,1,,\n1000,1000,1,-500,5,,\n");
    std::ofstream days(run + "/memg_test_days.csv");
    days << "order,data_day,date,cost_usd,carbon_kg,unmet_electricity_kwh,unmet_heat_kwh,return,cumulative_cost_kusd,"
            "battery_soc_end,thermal_soc_end\n";
    for (int d = 1; d <= 3; ++d) days << d << "," << d << ",2023-01-0" << d << ",1000,1,0,0,-1," << d * (1 + seed) << ",0.5,0.5\n";
  }
  // A Hopper run beside them: no test cost of its own, so no chart for its task.
  WriteRun(base_ + "/memg/hopper", "algorithm: TD3\ntask { name: \"Hopper-v4\" }\n", "0,0,0.1,10,1,,\n");
  const std::string out = base_ + "/report_memg";
  ASSERT_EQ(Report({base_ + "/memg", "--out", out}), 0);
  const std::string md = Slurp(out + "/report.md");
  EXPECT_NE(md.find("## Cumulative test cost (the paper's Fig. 12)"), std::string::npos) << md;
  const std::string svg = Slurp(out + "/test_cost_MEMG-v0.svg");
  ASSERT_EQ(testing_support::XmlProblem(svg), "") << svg;
  EXPECT_NE(svg.find("data-label=\"TD3 (2 seeds)\""), std::string::npos);
  EXPECT_NE(svg.find(">cumulative cost (k$)</text>"), std::string::npos);
  // Means 1.5, 3, 4.5 with a band: one line, one band.
  const std::vector<std::string> names = testing_support::XmlElementNames(svg);
  EXPECT_EQ(std::count(names.begin(), names.end(), "polyline"), 1);
  EXPECT_EQ(std::count(names.begin(), names.end(), "polygon"), 1);
  EXPECT_TRUE(fs::exists(out + "/curves_Hopper-v4.svg"));
  EXPECT_FALSE(fs::exists(out + "/test_cost_Hopper-v4.svg"));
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
