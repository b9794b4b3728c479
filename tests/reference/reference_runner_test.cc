// The reference runner on a tiny budget: every algorithm config runs to completion with the documented outputs;
// the same seed writes the same curve and generation records; step accounting holds per generation.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/config.h"
#include "deploy/reference/reference_runner.h"

namespace lcerl::reference {
namespace {

// The shipped models, from the build tree (the test binary is not installed next to share/).
const bool kModelDirSet = [] { return setenv("LCERL_MODEL_DIR", LCERL_TEST_MODEL_DIR, 0) == 0; }();

std::string SourceDir() {
  const char* dir = std::getenv("LCERL_SOURCE_DIR");
  return dir != nullptr ? dir : LCERL_TEST_SOURCE_DIR;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

// The curve without the wall_seconds column.
std::string CurveWithoutWallTime(const std::string& path) {
  std::string out;
  for (const std::string& line : Lines(ReadFile(path))) {
    std::vector<std::string> cells = Split(line);
    cells.erase(cells.begin() + 2);
    for (const std::string& c : cells) out += c + ",";
    out += "\n";
  }
  return out;
}

// A tiny budget: 3,000 steps, warm-up 500, late start at 1,000, small networks and sample sizes.
std::vector<std::string> TinyOverrides() {
  return {"budget.counted_steps=3000", "td3.start_steps=500", "lcerl.delta=0.3333333333333333",
          "eval.interval_steps=1000", "eval.episodes=2",   "td3.hidden_width=32",
          "td3.batch_size=32",        "td3.threads=1",     "lcerl.sgd_steps=5",
          "lcerl.sgd_batch=32",       "lcerl.cluster_states=64", "lcerl.sensitivity_states=32",
          "lcerl.kmeans_restarts=2",  "lcerl.final_eval_episodes=2"};
}

std::string RunConfigFile(const std::string& name, const std::string& out_name,
                          std::vector<std::string> extra = {}) {
  std::vector<std::string> overrides = TinyOverrides();
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  auto config = config::LoadRunConfig(SourceDir() + "/deploy/configs/" + name + ".pbtxt", overrides);
  EXPECT_TRUE(config.ok()) << config.status().ToString();
  if (!config.ok()) return "/nonexistent";
  const std::string out = (std::filesystem::temp_directory_path() / ("lcerl_reference_test_" + out_name)).string();
  std::filesystem::remove_all(out);
  const Status status = RunReference(*config, out);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return out;
}

void ExpectCompleteRun(const std::string& out) {
  for (const char* file : {"config.pbtxt", "curve.csv", "generations.jsonl", "final_actor.pb"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << out << "/" << file;
  }
  const std::vector<std::string> curve = Lines(ReadFile(out + "/curve.csv"));
  ASSERT_EQ(curve.size(), 5u) << out;  // header + rows at 0, 1000, 2000, 3000
  EXPECT_EQ(curve[0],
            "counted_steps,total_env_steps,wall_seconds,rl_return_mean,rl_return_std,best_archive_return_mean,"
            "best_archive_return_std");
  for (int r = 0; r < 4; ++r) EXPECT_EQ(Split(curve[r + 1])[0], std::to_string(1000 * r));
}

TEST(ReferenceRunner, LcerlRunsAndIsDeterministic) {
  const std::string a = RunConfigFile("lcerl", "lcerl_a");
  const std::string b = RunConfigFile("lcerl", "lcerl_b");
  ExpectCompleteRun(a);
  EXPECT_EQ(CurveWithoutWallTime(a + "/curve.csv"), CurveWithoutWallTime(b + "/curve.csv"));
  EXPECT_EQ(ReadFile(a + "/generations.jsonl"), ReadFile(b + "/generations.jsonl"));
  const std::vector<std::string> generations = Lines(ReadFile(a + "/generations.jsonl"));
  ASSERT_FALSE(generations.empty());
  // The first generation comes right after the first RL episode that reaches T_EA = 1,000.
  EXPECT_NE(generations[0].find("\"generation\":0,"), std::string::npos);
  const size_t at = generations[0].find("\"counted_steps\":") + 16;
  EXPECT_GE(std::stoll(generations[0].substr(at)), 1000);
  EXPECT_NE(generations[0].find("\"operator\":\"dopm\""), std::string::npos);
  EXPECT_NE(generations[0].find("\"operator\":\"sgd\""), std::string::npos);
  EXPECT_NE(generations[0].find("\"archive_elites\":["), std::string::npos);
  // A different seed gives a different run.
  const std::string c = RunConfigFile("lcerl", "lcerl_c", {"seed=1"});
  EXPECT_NE(CurveWithoutWallTime(a + "/curve.csv"), CurveWithoutWallTime(c + "/curve.csv"));
}

TEST(ReferenceRunner, EveryAblationConfigRunsToCompletion) {
  for (const char* name : {"lcerl_no_late_start", "lcerl_early_stop", "lcerl_proximal", "lcerl_no_cluster"}) {
    SCOPED_TRACE(name);
    const std::string out = RunConfigFile(name, name);
    ExpectCompleteRun(out);
    const std::vector<std::string> generations = Lines(ReadFile(out + "/generations.jsonl"));
    ASSERT_FALSE(generations.empty());
    const std::string& first = generations[0];
    if (std::string(name) == "lcerl_no_late_start") {
      const size_t at = first.find("\"counted_steps\":") + 16;
      EXPECT_LT(std::stoll(first.substr(at)), 1000);  // EA from the first episode
    }
    if (std::string(name) == "lcerl_early_stop") {
      for (const std::string& g : generations) {  // early stop at 0.6 * 3000 = 1800
        const size_t at = g.find("\"counted_steps\":") + 16;
        EXPECT_LT(std::stoll(g.substr(at)), 1800);
      }
    }
    if (std::string(name) == "lcerl_proximal") {
      EXPECT_EQ(first.find("\"operator\":\"dopm\""), std::string::npos);
      EXPECT_NE(first.find("\"operator\":\"proximal\",\"sigma_rounds\":1"), std::string::npos);
    }
    if (std::string(name) == "lcerl_no_cluster") {
      EXPECT_NE(first.find("\"archive\":[]"), std::string::npos);
      EXPECT_NE(first.find("\"elites\":[" ), std::string::npos);
    }
  }
}

TEST(ReferenceRunner, BaselinesDelegateToTheEmbeddedTrainer) {
  for (const char* name : {"td3", "ddpg"}) {
    SCOPED_TRACE(name);
    if (!std::filesystem::exists(SourceDir() + "/deploy/configs/" + name + ".pbtxt")) GTEST_SKIP() << name;
    const std::string out = RunConfigFile(name, name);
    ExpectCompleteRun(out);
    EXPECT_EQ(ReadFile(out + "/generations.jsonl"), "");
  }
}

// The TD3 baseline is LCERL's RL actor alone (one RlTrainer, the same streams): until the EA starts at j = 1,000
// both runs of a seed take the same steps, so their curves agree there, and only there.
TEST(ReferenceRunner, Td3BaselineIsLcerlUntilTheEaStarts) {
  const std::vector<std::string> same_buffer = {"td3.replay_capacity=3000"};
  const std::vector<std::string> lcerl = Lines(ReadFile(RunConfigFile("lcerl", "shared_lcerl", same_buffer) + "/curve.csv"));
  const std::vector<std::string> td3 = Lines(ReadFile(RunConfigFile("td3", "shared_td3", same_buffer) + "/curve.csv"));
  ASSERT_EQ(lcerl.size(), 5u);
  ASSERT_EQ(td3.size(), 5u);
  auto without_wall_time = [](const std::string& line) {
    std::vector<std::string> cells = Split(line);
    cells.erase(cells.begin() + 2);
    return cells;
  };
  for (int row = 1; row <= 2; ++row) {  // j = 0 and j = 1,000
    std::vector<std::string> a = without_wall_time(lcerl[row]), b = without_wall_time(td3[row]);
    ASSERT_GE(a.size(), 4u);
    a.resize(4);  // the archive columns are LCERL's own
    b.resize(4);
    EXPECT_EQ(a, b) << "row " << row;
  }
  EXPECT_NE(without_wall_time(lcerl[4])[2], without_wall_time(td3[4])[2]);  // after the EA, not the same run
}

// A run whose training goes non-finite stops with Diverged saying what and when; it does not crash or go on with
// NaNs. A reward weight of 1e30 makes the first TD3 update's critic loss overflow (j = 500, after the warm-up).
TEST(ReferenceRunner, DivergedTrainingStopsSayingWhatAndWhen) {
  for (const char* name : {"lcerl", "td3"}) {
    SCOPED_TRACE(name);
    std::vector<std::string> overrides = TinyOverrides();
    overrides.push_back("task.forward_reward_weight=1e30");
    auto config = config::LoadRunConfig(SourceDir() + "/deploy/configs/" + name + ".pbtxt", overrides);
    ASSERT_TRUE(config.ok()) << config.status().ToString();
    const std::string out = (std::filesystem::temp_directory_path() / ("lcerl_reference_test_diverged_" +
                                                                       std::string(name))).string();
    std::filesystem::remove_all(out);
    const Status s = RunReference(*config, out);
    EXPECT_EQ(s.code(), Status::Code::kDiverged) << s.ToString();
    EXPECT_NE(s.message().find("critic loss"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("TD3 update 1:"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("step 500"), std::string::npos) << s.message();
    EXPECT_FALSE(std::filesystem::exists(out + "/final_actor.pb"));
    EXPECT_FALSE(std::filesystem::exists(out + "/output.json"));
    const std::vector<std::string> curve = Lines(ReadFile(out + "/curve.csv"));
    ASSERT_EQ(curve.size(), 2u);  // the header and the row at j = 0, before the divergence
  }
}

// Per generation: paper-literal counted steps grow by exactly the elites' steps; every-step mode counts all.
TEST(ReferenceRunner, GenerationRecordsAccountForSteps) {
  auto field = [](const std::string& g, const std::string& key) {
    return std::stoll(g.substr(g.find("\"" + key + "\":") + key.size() + 3));
  };
  auto elite_steps = [](const std::string& g) {
    const size_t begin = g.find("\"elite_steps\":[") + 15;
    int64_t sum = 0;
    for (const std::string& cell : Split(g.substr(begin, g.find(']', begin) - begin))) {
      if (!cell.empty()) sum += std::stoll(cell);
    }
    return sum;
  };
  const std::string literal = RunConfigFile("lcerl", "accounting_literal");
  for (const std::string& g : Lines(ReadFile(literal + "/generations.jsonl"))) {
    EXPECT_EQ(field(g, "counted_steps_end") - field(g, "counted_steps"), elite_steps(g));
    EXPECT_GT(field(g, "total_env_steps_end") - field(g, "total_env_steps"), elite_steps(g));
  }
  const std::string every = RunConfigFile("lcerl", "accounting_every", {"budget.counting=EVERY_STEP"});
  ExpectCompleteRun(every);
  for (const std::string& g : Lines(ReadFile(every + "/generations.jsonl"))) {
    EXPECT_EQ(field(g, "counted_steps"), field(g, "total_env_steps"));
    EXPECT_EQ(field(g, "counted_steps_end"), field(g, "total_env_steps_end"));
  }
}

// ERL (coordinator/erl_driver.h) in the reference runner: a small population, two episodes each; the run writes
// the documented files, its generations follow each other with the population's episodes in them, generation 0
// evaluates the initial population and generation 1 the epoch's (elite copies among them), and a seed gives the
// same run twice.
std::vector<std::string> TinyErl() {
  return {"erl.population_size=4", "erl.episodes_per_actor=2", "erl.elite_fraction=0.25", "erl.sync_period=2"};
}

TEST(ReferenceRunner, ErlRunsAndIsDeterministic) {
  const std::string a = RunConfigFile("erl", "erl_a", TinyErl());
  const std::string b = RunConfigFile("erl", "erl_b", TinyErl());
  ExpectCompleteRun(a);
  EXPECT_TRUE(std::filesystem::exists(a + "/output.json"));
  EXPECT_TRUE(std::filesystem::exists(a + "/best_archive_actor.pb"));
  EXPECT_EQ(CurveWithoutWallTime(a + "/curve.csv"), CurveWithoutWallTime(b + "/curve.csv"));
  EXPECT_EQ(ReadFile(a + "/generations.jsonl"), ReadFile(b + "/generations.jsonl"));
  EXPECT_EQ(ReadFile(a + "/final_actor.pb"), ReadFile(b + "/final_actor.pb"));
  const std::vector<std::string> generations = Lines(ReadFile(a + "/generations.jsonl"));
  ASSERT_GE(generations.size(), 2u);
  auto field = [](const std::string& g, const std::string& key) {
    return std::stoll(g.substr(g.find("\"" + key + "\":") + key.size() + 3));
  };
  EXPECT_EQ(field(generations[0], "counted_steps"), 0) << "ERL evaluates its population from the first step";
  for (size_t i = 0; i + 1 < generations.size(); ++i)
    EXPECT_EQ(field(generations[i + 1], "counted_steps"), field(generations[i], "counted_steps_end")) << i;
  for (const std::string& g : generations) {
    const size_t begin = g.find("\"elite_steps\":[") + 15;
    const std::vector<std::string> steps = Split(g.substr(begin, g.find(']', begin) - begin));
    EXPECT_EQ(steps.size(), 8u) << "4 individuals x 2 episodes: " << g;
    int64_t sum = 0;
    for (const std::string& cell : steps) sum += std::stoll(cell);
    EXPECT_GT(field(g, "counted_steps_end") - field(g, "counted_steps"), sum) << "and the RL episode";
  }
  EXPECT_NE(generations[0].find("\"operator\":\"initial\""), std::string::npos) << generations[0];
  EXPECT_NE(generations[1].find("\"operator\":\"elite_copy\""), std::string::npos) << generations[1];
  std::vector<std::string> other_seed = TinyErl();
  other_seed.push_back("seed=1");
  const std::string c = RunConfigFile("erl", "erl_c", other_seed);
  EXPECT_NE(ReadFile(a + "/generations.jsonl"), ReadFile(c + "/generations.jsonl"));
}

// CEM-RL (coordinator/cemrl_driver.h) in the reference runner: pure CEM until j > 1,000, then the first half of each
// population trained; the run writes the documented files, every generation evaluates 4 samples once, the
// trained ones are marked, the curve's RL actor is the distribution's mean (it moves though no RL episode runs),
// and a seed gives the same run twice.
std::vector<std::string> TinyCemRl() {
  return {"cemrl.population_size=4", "cemrl.trained_individuals=2", "cemrl.parents=2", "cemrl.gradient_start_steps=1000"};
}

TEST(ReferenceRunner, CemRlRunsAndIsDeterministic) {
  const std::string a = RunConfigFile("cemrl", "cemrl_a", TinyCemRl());
  const std::string b = RunConfigFile("cemrl", "cemrl_b", TinyCemRl());
  ExpectCompleteRun(a);
  EXPECT_TRUE(std::filesystem::exists(a + "/output.json"));
  EXPECT_EQ(CurveWithoutWallTime(a + "/curve.csv"), CurveWithoutWallTime(b + "/curve.csv"));
  EXPECT_EQ(ReadFile(a + "/generations.jsonl"), ReadFile(b + "/generations.jsonl"));
  EXPECT_EQ(ReadFile(a + "/final_actor.pb"), ReadFile(b + "/final_actor.pb"));
  const std::vector<std::string> generations = Lines(ReadFile(a + "/generations.jsonl"));
  ASSERT_GE(generations.size(), 3u);
  auto field = [](const std::string& g, const std::string& key) {
    return std::stoll(g.substr(g.find("\"" + key + "\":") + key.size() + 3));
  };
  bool trained_seen = false;
  for (size_t i = 0; i < generations.size(); ++i) {
    const std::string& g = generations[i];
    const size_t begin = g.find("\"elite_steps\":[") + 15;
    const std::vector<std::string> steps = Split(g.substr(begin, g.find(']', begin) - begin));
    ASSERT_EQ(steps.size(), 4u) << g;
    int64_t sum = 0;
    for (const std::string& cell : steps) sum += std::stoll(cell);
    EXPECT_EQ(field(g, "counted_steps_end") - field(g, "counted_steps"), sum) << "only the samples' episodes count";
    const bool trained = g.find("\"operator\":\"cem+td3\"") != std::string::npos;
    EXPECT_EQ(trained, field(g, "counted_steps") > 1000) << g;
    trained_seen |= trained;
  }
  EXPECT_TRUE(trained_seen);
  const std::vector<std::string> curve = Lines(ReadFile(a + "/curve.csv"));
  EXPECT_NE(Split(curve[1])[3], Split(curve[4])[3]) << "the mean's return did not change";
  std::vector<std::string> other_seed = TinyCemRl();
  other_seed.push_back("seed=1");
  const std::string c = RunConfigFile("cemrl", "cemrl_c", other_seed);
  EXPECT_NE(ReadFile(a + "/generations.jsonl"), ReadFile(c + "/generations.jsonl"));
}

}  // namespace
}  // namespace lcerl::reference
