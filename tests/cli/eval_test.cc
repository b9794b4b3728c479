// `lcerl eval` against real runs of `lcerl train --runner reference`: a saved actor evaluated with the run's
// evaluation seed (config seed + eval.seed_offset) and episode count gives exactly the return the run recorded for
// it (LCERL's output.json, TD3's last curve row); --record-states writes one row per step whose rewards sum to the
// reported returns; bad usage exits 2, a file that cannot be written 1.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/config.h"
#include "tests/support/paths.h"
#include "tests/support/xml_check.h"
#include "tests/support/run_files.h"
#include "tests/support/subprocess.h"

namespace lcerl {
namespace {

using namespace std::chrono_literals;
using testing::BinPath;
using testing::SourcePath;
using testing::Subprocess;

using testing::ReadFile;

std::string TempDir(const std::string& name) { return testing::FreshTempDir("eval", name); }

std::vector<std::string> Split(const std::string& line, char sep = ',') {
  std::vector<std::string> cells;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, sep);) cells.push_back(cell);
  if (!line.empty() && line.back() == sep) cells.push_back("");
  return cells;
}

double Number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  EXPECT_TRUE(end != text.c_str() && *end == '\0') << "not a number: '" << text << "'";
  return v;
}

// The value of "key": in a one-line JSON object written by the project (a number, null, or an array of numbers).
std::string JsonField(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return "";
  const size_t begin = at + key.size() + 3;
  const size_t end = json[begin] == '[' ? json.find(']', begin) + 1 : json.find_first_of(",}", begin);
  return json.substr(begin, end - begin);
}

std::vector<double> JsonNumbers(const std::string& array) {
  std::vector<double> values;
  if (array.size() < 2) return values;
  for (const std::string& cell : Split(array.substr(1, array.size() - 2))) values.push_back(Number(cell));
  return values;
}

// Runs a command to its end; its stdout's first line, with the exit code in *code.
std::string RunLine(const std::vector<std::string>& argv, int* code) {
  Subprocess child(argv);
  const std::string line = child.ReadLine(120s).value_or("");
  *code = child.Wait();
  return line;
}

std::string Eval(std::vector<std::string> args) {
  args.insert(args.begin(), {BinPath("lcerl"), "eval"});
  int code = -1;
  const std::string json = RunLine(args, &code);
  EXPECT_EQ(code, 0) << json;
  return json;
}

void Train(const std::vector<std::string>& config_args, const std::string& out) {
  std::vector<std::string> argv = {BinPath("lcerl"), "train", "--runner", "reference", "--out", out, "--log-level",
                                   "warn"};
  argv.insert(argv.end(), config_args.begin(), config_args.end());
  int code = -1;
  RunLine(argv, &code);
  ASSERT_EQ(code, 0) << "lcerl train failed";
}

// What a run measures its actors with: the evaluation env's seed, and the effective config of the run.
config::RunConfig RunConfigOf(const std::string& run_dir) {
  auto config = config::LoadRunConfig(run_dir + "/config.pbtxt", {});
  EXPECT_TRUE(config.ok()) << config.status().ToString();
  return config.ok() ? *config : config::RunConfig();
}
std::string EvalSeed(const config::RunConfig& c) {
  return std::to_string(c.seed() + static_cast<uint64_t>(c.eval().seed_offset()));
}

// A tiny TD3 run: 2,000 steps of Hopper-v4, 3 evaluation episodes per curve row.
std::string TrainTinyTd3(const std::string& name) {
  const std::string out = TempDir(name);
  Train({"--config", SourcePath("deploy/configs/td3.pbtxt"), "--set", "seed=3", "--set", "budget.counted_steps=2000",
         "--set", "td3.start_steps=500", "--set", "eval.interval_steps=1000", "--set", "eval.episodes=3", "--set",
         "td3.hidden_width=32", "--set", "td3.batch_size=32", "--set", "td3.threads=1"},
        out);
  return out;
}

TEST(EvalTest, ReproducesTheReturnLcerlRecordedForItsOutputActor) {
  const std::string out = TempDir("lcerl");
  Train({"--config", SourcePath("tests/service/tiny_lockstep.pbtxt")}, out);
  const std::string output = ReadFile(out + "/output.json");
  ASSERT_FALSE(output.empty());
  // Algorithm 1 lines 37-38: the saved actor is the RL actor or the best elite, whichever output.json names.
  const std::string chosen = JsonField(output, "output");
  ASSERT_TRUE(chosen == "\"rl\"" || chosen == "\"best_elite\"") << output;
  const double recorded = Number(JsonField(output, chosen == "\"rl\"" ? "rl_return_mean" : "best_elite_return_mean"));
  const config::RunConfig config = RunConfigOf(out);
  const int episodes = config.lcerl().final_eval_episodes();

  const std::string json = Eval({"--actor", out + "/final_actor.pb", "--task", config.task().name(), "--episodes",
                                 std::to_string(episodes), "--seed", EvalSeed(config)});
  EXPECT_EQ(Number(JsonField(json, "return_mean")), recorded) << json << "\n" << output;
  const std::vector<double> returns = JsonNumbers(JsonField(json, "returns"));
  ASSERT_EQ(returns.size(), static_cast<size_t>(episodes)) << json;
  double sum = 0, sum_sq = 0;
  for (double r : returns) sum += r;
  const double mean = sum / episodes;
  for (double r : returns) sum_sq += (r - mean) * (r - mean);
  EXPECT_EQ(mean, recorded);
  EXPECT_EQ(Number(JsonField(json, "return_std")), std::sqrt(sum_sq / episodes));  // population std, as the runs'
  EXPECT_EQ(Number(JsonField(json, "return_min")), *std::min_element(returns.begin(), returns.end()));
  EXPECT_EQ(Number(JsonField(json, "return_max")), *std::max_element(returns.begin(), returns.end()));
}

TEST(EvalTest, ReproducesTd3sLastCurveRowFromTheRunsConfig) {
  const std::string out = TrainTinyTd3("td3");
  std::stringstream curve(ReadFile(out + "/curve.csv"));
  std::string header, row, last_row;
  ASSERT_TRUE(std::getline(curve, header));
  while (std::getline(curve, row)) last_row = row;
  ASSERT_EQ(Split(header)[3], "rl_return_mean");
  ASSERT_EQ(Split(header)[4], "rl_return_std");
  const std::vector<std::string> cells = Split(last_row);
  ASSERT_EQ(cells[0], "2000") << "the last row is at the budget, measuring the final actor";
  const double recorded = Number(cells[3]);
  const config::RunConfig config = RunConfigOf(out);
  // --config: the task and its options from the run itself.
  const std::string json = Eval({"--actor", out + "/final_actor.pb", "--config", out + "/config.pbtxt", "--episodes",
                                 std::to_string(config.eval().episodes()), "--seed", EvalSeed(config)});
  EXPECT_NE(json.find("\"task\":\"Hopper-v4\""), std::string::npos) << json;
  EXPECT_EQ(Number(JsonField(json, "return_mean")), recorded) << json << "\n" << last_row;
  EXPECT_EQ(Number(JsonField(json, "return_std")), Number(cells[4])) << json << "\n" << last_row;
  // Another seed means other episodes: the equality above is not a coincidence of the policy alone.
  const std::string other = Eval({"--actor", out + "/final_actor.pb", "--config", out + "/config.pbtxt",
                                  "--episodes", std::to_string(config.eval().episodes()), "--seed", "0"});
  EXPECT_NE(Number(JsonField(other, "return_mean")), recorded) << other;
}

TEST(EvalTest, RecordStatesWritesEveryStepAndItsRewardsSumToTheReturns) {
  const std::string out = TrainTinyTd3("record");
  const std::string csv = out + "/states.csv";
  const std::vector<std::string> common = {"--actor", out + "/final_actor.pb", "--task", "Hopper-v4", "--episodes",
                                           "3", "--seed", "11"};
  std::vector<std::string> recording = common;
  recording.insert(recording.end(), {"--record-states", csv});
  const std::string json = Eval(recording);
  EXPECT_EQ(JsonField(json, "record_states"), "\"" + csv + "\"");
  // Recording changes nothing in what is evaluated.
  const std::string plain = Eval(common);
  EXPECT_EQ(JsonField(json, "returns"), JsonField(plain, "returns"));
  const std::vector<double> returns = JsonNumbers(JsonField(json, "returns"));
  ASSERT_EQ(returns.size(), 3u);

  std::stringstream file(ReadFile(csv));
  std::string line;
  ASSERT_TRUE(std::getline(file, line));
  std::string expected_header = "episode,step,reward,terminated,truncated,x_position";
  for (int i = 0; i < 11; ++i) expected_header += ",obs_" + std::to_string(i);  // Hopper-v4: 11 -> 3
  for (int i = 0; i < 3; ++i) expected_header += ",action_" + std::to_string(i);
  ASSERT_EQ(line, expected_header);
  std::vector<double> sums(3, 0.0);
  std::vector<int> steps(3, 0);
  int64_t rows = 0, last_episode = 0;
  bool last_done = true;
  while (std::getline(file, line)) {
    const std::vector<std::string> c = Split(line);
    ASSERT_EQ(c.size(), 6u + 11 + 3) << line;
    const int e = std::stoi(c[0]);
    ASSERT_TRUE(e >= 0 && e < 3) << line;
    if (e != last_episode) {
      EXPECT_TRUE(last_done) << "episode " << last_episode << " ended without terminated or truncated";
      EXPECT_EQ(e, last_episode + 1);
      last_episode = e;
    } else if (rows > 0) {
      EXPECT_FALSE(last_done) << "a step after the end of episode " << e;
    }
    EXPECT_EQ(std::stoi(c[1]), steps[e]++) << line;
    sums[e] += Number(c[2]);  // in step order, in double: as the evaluation sums its return
    last_done = c[3] == "1" || c[4] == "1";
    for (size_t k = 6; k < c.size(); ++k) EXPECT_TRUE(std::isfinite(Number(c[k]))) << line;
    ++rows;
  }
  EXPECT_TRUE(last_done);
  EXPECT_EQ(last_episode, 2);
  EXPECT_EQ(rows, static_cast<int64_t>(Number(JsonField(json, "env_steps"))));
  for (int e = 0; e < 3; ++e) EXPECT_EQ(sums[e], returns[e]) << "episode " << e;
}

// The microgrid's test split with --out: the JSON line names every file, the per-day CSV has a row a day, and the
// charts (cumulative cost, the first test day's electric supply stacked by source, storage) are well-formed.
TEST(EvalTest, MemgTestSplitWritesItsTablesAndCharts) {
  const std::string out = TempDir("memg_split");
  const std::string json = Eval({"--baseline", "rule", "--task", "MEMG-v0", "--split", "test", "--out", out});
  for (const char* key : {"per_day_csv", "cumulative_cost_svg", "dispatch_svg", "soc_svg"})
    EXPECT_NE(json.find(std::string("\"") + key + "\":\"" + out + "/"), std::string::npos) << key << ": " << json;
  std::istringstream days(ReadFile(out + "/memg_test_days.csv"));
  int lines = 0;
  for (std::string line; std::getline(days, line);) ++lines;
  EXPECT_EQ(lines, 1 + 125) << "a header and the 125 test days";
  const std::string dispatch = ReadFile(out + "/memg_dispatch.svg");
  ASSERT_EQ(testing_support::XmlProblem(dispatch), "") << dispatch;
  size_t areas = 0;
  for (size_t at = dispatch.find("class=\"area\""); at != std::string::npos; at = dispatch.find("class=\"area\"", at + 1))
    ++areas;
  EXPECT_EQ(areas, 5u) << "PV, CHP, battery discharge, grid import, shortfall";
  for (const char* label : {"PV", "CHP", "grid import", "electric load", "load + charging + export + spill"})
    EXPECT_NE(dispatch.find(std::string("data-label=\"") + label + "\""), std::string::npos) << label;
  EXPECT_NE(dispatch.find("(first test day): electric supply"), std::string::npos);
  const std::string soc = ReadFile(out + "/memg_soc.svg");
  ASSERT_EQ(testing_support::XmlProblem(soc), "") << soc;
  EXPECT_NE(soc.find("data-label=\"thermal store\""), std::string::npos);
  EXPECT_EQ(testing_support::XmlProblem(ReadFile(out + "/memg_test_cost.svg")), "");
}

TEST(EvalTest, BadUsageExitsTwoAndAnUnwritableRecordOne) {
  const std::string out = TrainTinyTd3("usage");
  const std::string actor = out + "/final_actor.pb";
  auto exit_code = [](std::vector<std::string> args) {
    args.insert(args.begin(), {BinPath("lcerl"), "eval"});
    int code = -1;
    RunLine(args, &code);
    return code;
  };
  EXPECT_EQ(exit_code({"--task", "Hopper-v4"}), 2);                                        // no actor
  EXPECT_EQ(exit_code({"--actor", actor}), 2);                                             // no task
  EXPECT_EQ(exit_code({"--actor", actor, "--task", "Hopper-v4", "--episodes", "0"}), 2);
  EXPECT_EQ(exit_code({"--actor", actor, "--task", "NoSuchTask-v0"}), 2);
  EXPECT_EQ(exit_code({"--actor", actor, "--task", "Walker2d-v4"}), 2);                    // 11 -> 3 vs 17 -> 6
  EXPECT_EQ(exit_code({"--actor", actor, "--task", "Hopper-v4", "--out", out}), 2);        // --split only
  EXPECT_EQ(exit_code({"--actor", actor, "--task", "Hopper-v4", "--episodes", "1", "--record-states",
                       out + "/no/such/dir/states.csv"}),
            1);
  EXPECT_EQ(exit_code({"--help"}), 0);
}

}  // namespace
}  // namespace lcerl
