// LcerlDriver over in-memory ports: no env, no network, no DDS. The ports count steps like a run would and record
// every call, so these tests pin down Algorithm 1's order, the late-start gate, archive re-evaluation, the output
// choice and the driver's checkpoint state.
#include "coordinator/lcerl_driver.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/config.h"
#include "common/nn/actor_file.h"
#include "common/nn/flat_params.h"

namespace lcerl::coordinator {
namespace {

constexpr int kRlEpisodeSteps = 100;
constexpr int kEliteEpisodeSteps = 40;

std::string TempDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "lcerl_driver_test_" + std::to_string(getpid()) + "_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

config::RunConfig Config(const std::vector<std::string>& overrides = {}) {
  config::RunConfig config;
  const std::string text =
      "algorithm: LCERL seed: 3 task { name: \"Hopper-v4\" }"
      " lcerl { delta: 0.5 population_size: 4 clusters: 2 archive_size: 6 cluster_states: 8 kmeans_restarts: 1 }"
      " budget { counted_steps: 1000 }";
  EXPECT_TRUE(config::ParseRunConfigText(text, "test", &config).ok());
  for (const std::string& o : overrides) EXPECT_TRUE(config::ApplyOverride(o, &config).ok()) << o;
  config::FillDefaults(&config);
  EXPECT_TRUE(config::ValidateRunConfig(config, "test").ok());
  return config;
}

// Ports that take fixed-length episodes and give every actor a fitness read off its first parameter, so that the
// tests know which actor is best.
class FakePorts : public DriverPorts {
 public:
  explicit FakePorts(const config::RunConfig& config) : budget_(config.budget().counted_steps()) {
    shape_.sizes = {3, 4, 2};
    shape_.output = nn::OutputActivation::kTanhScaled;
    rl_params_.assign(nn::ParamCount(shape_), 0.5f);
  }

  StepCounts Counts() const override { return {counted_, total_}; }
  const nn::MlpShape& ActorShape() const override { return shape_; }
  bool TrainingDone() const override { return counted_ >= budget_; }
  Status BetweenEpisodes(const Driver& driver) override {
    calls.push_back("between");
    driver_generation_seen.push_back(driver.generation());
    return Status::OK();
  }
  Status RlPhase() override {
    calls.push_back("rl@" + std::to_string(counted_));
    Count(kRlEpisodeSteps, /*counted=*/true);
    return Status::OK();
  }
  Status AwaitRlProgress() override {
    calls.push_back("await");
    return Status::OK();
  }
  Status RlActor(DriverActor* actor) override {
    calls.push_back("rl_actor");
    *actor = {-1, 0, rl_params_};
    return Status::OK();
  }
  Status Fitness(uint64_t generation, const std::vector<float>& params, double* fitness) override {
    calls.push_back("fitness");
    EXPECT_EQ(params, rl_params_);
    Count(10, /*counted=*/false);
    *fitness = 1.0 + static_cast<double>(generation);
    return Status::OK();
  }
  Status MakeChildren(uint64_t generation, const std::vector<float>& parent, double f_before,
                      std::vector<DriverChild>* children) override {
    calls.push_back("children");
    EXPECT_EQ(f_before, 1.0 + static_cast<double>(generation));
    EXPECT_EQ(parent, rl_params_);
    for (DriverChild& c : *children) {
      // Fitness grows with the id: the newest child is the best.
      c.params.assign(parent.size(), static_cast<float>(c.record.id));
      c.record.fitness = c.record.id == nan_fitness_child ? std::nan("") : static_cast<double>(c.record.id);
      Count(10, /*counted=*/false);
    }
    children_seen.push_back(*children);
    return Status::OK();
  }
  int64_t nan_fitness_child = -1;  // the child whose fitness comes back NaN (a diverged actor), if any
  Status ClusterStates(uint64_t, std::vector<float>* states) override {
    calls.push_back("cluster_states");
    states->clear();
    for (int i = 0; i < 8 * shape_.input_dim(); ++i) states->push_back(static_cast<float>(i % 5) - 2.0f);
    return Status::OK();
  }
  Status RunElites(uint64_t generation, const std::vector<DriverActor>& elites, const std::vector<uint64_t>& streams,
                   std::vector<EliteEpisode>* episodes) override {
    calls.push_back("elites");
    elites_seen.push_back(elites);
    EXPECT_EQ(streams.size(), elites.size());
    for (size_t e = 0; e < streams.size(); ++e) EXPECT_EQ(streams[e], generation * 4 + e) << "EliteTask(g, N = 4, e)";
    for (const DriverActor& e : elites) {
      if (counted_ >= budget_) break;
      const int64_t steps = std::min<int64_t>(kEliteEpisodeSteps, budget_ - counted_);
      Count(steps, /*counted=*/true);
      episodes->push_back({elite_return, steps, steps == kEliteEpisodeSteps});
      (void)e;
    }
    return elites_status;
  }
  void BestArchiveChanged(const DriverActor& best) override {
    calls.push_back("best");
    best_ids.push_back(best.id);
  }
  Status GenerationDone(const io::GenerationRecord& record, double) override {
    calls.push_back("done");
    records.push_back(record);
    return Status::OK();
  }
  Status EndTraining() override {
    calls.push_back("end");
    return Status::OK();
  }
  Status MeasureOutput(const DriverActor* best_elite, OutputMeasurement* out) override {
    calls.push_back("measure");
    measured_best_elite = best_elite ? best_elite->id : -1;
    out->rl_params = rl_params_;
    out->rl = {rl_return, 1};
    out->best_elite = {best_elite_return, 2};
    return Status::OK();
  }
  RunTotals Totals() const override { return {12.5, 7, 3.5}; }

  // What the tests set and read.
  double elite_return = 50, rl_return = 100, best_elite_return = 10;
  Status elites_status = Status::OK();
  std::vector<std::string> calls;
  std::vector<int64_t> driver_generation_seen, best_ids;
  std::vector<std::vector<DriverChild>> children_seen;
  std::vector<std::vector<DriverActor>> elites_seen;
  std::vector<io::GenerationRecord> records;
  int64_t measured_best_elite = -2;
  std::vector<float> rl_params_;

 private:
  void Count(int64_t steps, bool counted) {
    total_ += steps;
    if (counted) counted_ += steps;
  }
  int64_t budget_;
  int64_t counted_ = 0, total_ = 0;
  nn::MlpShape shape_;
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(LcerlDriver, GenerationStepsInAlgorithmOrderAfterTheGate) {
  const config::RunConfig config = Config();
  FakePorts ports(config);
  LcerlDriver driver(config, TempDir("order"), &ports);
  ASSERT_TRUE(driver.Run().ok());
  // delta 0.5 of 1000: RL episodes alone (each followed by a wait) until j = 500, then a generation after each.
  const std::vector<std::string> before_gate = {"between", "rl@0",   "await", "between", "rl@100", "await",
                                                "between", "rl@200", "await", "between", "rl@300", "await",
                                                "between", "rl@400"};
  ASSERT_GE(ports.calls.size(), before_gate.size());
  EXPECT_EQ(std::vector<std::string>(ports.calls.begin(), ports.calls.begin() + before_gate.size()), before_gate);
  const std::vector<std::string> generation = {"rl_actor", "fitness", "children", "cluster_states",
                                               "elites",   "best",    "done"};
  EXPECT_EQ(std::vector<std::string>(ports.calls.begin() + before_gate.size(),
                                     ports.calls.begin() + before_gate.size() + generation.size()),
            generation);
  // The run ends with the last curve row and files, then the output measurements.
  ASSERT_GE(ports.calls.size(), 2u);
  EXPECT_EQ(ports.calls[ports.calls.size() - 2], "end");
  EXPECT_EQ(ports.calls.back(), "measure");

  // Generation g's child ids are g*N+i; even i proximal (DOPM by default), odd SGD.
  ASSERT_FALSE(ports.children_seen.empty());
  for (size_t g = 0; g < ports.children_seen.size(); ++g) {
    ASSERT_EQ(ports.children_seen[g].size(), 4u);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(ports.children_seen[g][i].record.id, static_cast<int64_t>(g * 4 + i));
      EXPECT_EQ(ports.children_seen[g][i].record.op, i % 2 ? "sgd" : "dopm");
    }
  }
  // Records carry the counts at each generation's start and end and the episodes run.
  ASSERT_EQ(ports.records.size(), ports.children_seen.size());
  EXPECT_EQ(ports.records[0].generation, 0);
  EXPECT_EQ(ports.records[0].counted_steps, 500);
  EXPECT_GT(ports.records[0].counted_steps_end, 500);
  for (const io::GenerationRecord& r : ports.records) {
    EXPECT_EQ(r.elite_returns.size(), r.elite_steps.size());
    EXPECT_FALSE(r.elites.empty());  // E_K plus the top of the population
  }
  EXPECT_EQ(driver.generation(), static_cast<int64_t>(ports.records.size()));
  // At each loop top the driver's state has the generations done so far: 0 until the gate, then one more each time.
  ASSERT_FALSE(ports.driver_generation_seen.empty());
  EXPECT_EQ(ports.driver_generation_seen.front(), 0);
  for (size_t i = 1; i < ports.driver_generation_seen.size(); ++i)
    EXPECT_LE(ports.driver_generation_seen[i] - ports.driver_generation_seen[i - 1], 1) << i;
  EXPECT_GE(ports.driver_generation_seen.back(), driver.generation() - 1);
}

TEST(LcerlDriver, NoLateStartRunsAGenerationAfterEveryEpisodeAndEarlyStopEndsThem) {
  const config::RunConfig config = Config({"lcerl.late_start=false", "lcerl.early_stop_fraction=0.3"});
  FakePorts ports(config);
  LcerlDriver driver(config, TempDir("gate"), &ports);
  ASSERT_TRUE(driver.Run().ok());
  ASSERT_FALSE(ports.records.empty());
  EXPECT_EQ(ports.records[0].counted_steps, kRlEpisodeSteps);
  for (const io::GenerationRecord& r : ports.records) EXPECT_LT(r.counted_steps, 300);
  // After the early stop, RL episodes only.
  const auto last_done = std::find(ports.calls.rbegin(), ports.calls.rend(), "done").base();
  EXPECT_NE(std::find(last_done, ports.calls.end(), "await"), ports.calls.end());
  EXPECT_EQ(std::find(last_done, ports.calls.end(), "rl_actor"), ports.calls.end());
}

TEST(LcerlDriver, OutputIsTheBetterOfRlActorAndBestEliteByFreshEvaluation) {
  for (bool elite_wins : {false, true}) {
    const config::RunConfig config = Config();
    FakePorts ports(config);
    ports.rl_return = 100;
    ports.best_elite_return = elite_wins ? 150 : 90;
    const std::string dir = TempDir(elite_wins ? "elite" : "rl");
    LcerlDriver driver(config, dir, &ports);
    ASSERT_TRUE(driver.Run().ok());
    // The best of the last E by stored fitness (the newest child: ids grow with fitness) is the one measured.
    const std::vector<DriverActor>& last = ports.elites_seen.back();
    int64_t best = -1;
    for (const DriverActor& a : last) best = std::max(best, a.id);
    EXPECT_EQ(ports.measured_best_elite, best);
    const std::string json = ReadFile(dir + "/output.json");
    EXPECT_NE(json.find(elite_wins ? "\"output\":\"best_elite\"" : "\"output\":\"rl_actor\""), std::string::npos)
        << json;
    EXPECT_NE(json.find("\"updates\":7"), std::string::npos) << json;
    EXPECT_NE(json.find("\"generations\":" + std::to_string(driver.generation())), std::string::npos) << json;
    auto actor = nn::LoadActor(dir + "/final_actor.pb");
    ASSERT_TRUE(actor.ok()) << actor.status().ToString();
    const std::vector<float> expected =
        elite_wins ? std::vector<float>(ports.rl_params_.size(), static_cast<float>(best)) : ports.rl_params_;
    EXPECT_EQ(actor->params, expected);
    // The archive's best actor is saved beside it.
    auto best_archive = nn::LoadActor(dir + "/best_archive_actor.pb");
    ASSERT_TRUE(best_archive.ok());
    EXPECT_EQ(best_archive->params, driver.best_archive().params);
    EXPECT_EQ(driver.best_archive().id, driver.archive().Best()->id);
  }
}

TEST(LcerlDriver, ArchiveReevaluationFoldsWholeEliteEpisodesOnly) {
  for (bool reevaluate : {false, true}) {
    const config::RunConfig config = Config({reevaluate ? "lcerl.archive_reevaluation=true" : "lcerl.archive_reevaluation=false"});
    FakePorts ports(config);
    ports.elite_return = -1000;  // every elite episode pulls its archive entry down
    LcerlDriver driver(config, TempDir("reeval"), &ports);
    ASSERT_TRUE(driver.Run().ok());
    int reevaluated = 0;
    for (const ArchiveEntry& e : driver.archive().entries()) {
      if (e.evaluations > 1) {
        ++reevaluated;
        EXPECT_LT(e.fitness, 0) << e.id;
      } else {
        EXPECT_EQ(e.fitness, static_cast<double>(e.id));  // as made
      }
    }
    if (reevaluate) EXPECT_GT(reevaluated, 0);
    else EXPECT_EQ(reevaluated, 0);
  }
}

TEST(LcerlDriver, PortErrorEndsTheRunWithItAndWritesNoOutput) {
  const config::RunConfig config = Config();
  FakePorts ports(config);
  ports.elites_status = Status::Unavailable("worker pool gone");
  const std::string dir = TempDir("error");
  LcerlDriver driver(config, dir, &ports);
  const Status s = driver.Run();
  EXPECT_EQ(s.code(), Status::Code::kUnavailable);
  EXPECT_NE(s.message().find("worker pool gone"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir + "/output.json"));
  EXPECT_EQ(ports.calls.back(), "elites");
}

// A NaN fitness must never reach the archive or the clustering (it crashed SelectByClustering once): the run stops
// as diverged, naming the child, the generation and j.
TEST(LcerlDriver, ANonFiniteFitnessStopsTheRunAsDivergedBeforeSelection) {
  const config::RunConfig config = Config();
  FakePorts ports(config);
  ports.nan_fitness_child = 3;
  const std::string dir = TempDir("diverged");
  LcerlDriver driver(config, dir, &ports);
  const Status s = driver.Run();
  EXPECT_EQ(s.code(), Status::Code::kDiverged) << s.ToString();
  EXPECT_NE(s.message().find("child 3 is nan"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("generation 0"), std::string::npos) << s.message();
  EXPECT_EQ(ports.calls.back(), "children");  // no cluster states asked, no elites run
  EXPECT_FALSE(std::filesystem::exists(dir + "/output.json"));
}

TEST(LcerlDriver, StateRoundTripsAndAWrongSizedActorIsCorruption) {
  const config::RunConfig config = Config();
  FakePorts ports(config);
  LcerlDriver driver(config, TempDir("state"), &ports);
  ASSERT_TRUE(driver.Run().ok());
  LcerlDriverState state;
  driver.SaveTo(&state);
  const size_t actor_size = ports.rl_params_.size();

  FakePorts other_ports(config);
  LcerlDriver restored(config, TempDir("state2"), &other_ports);
  ASSERT_TRUE(restored.RestoreFrom(state, actor_size).ok());
  EXPECT_EQ(restored.generation(), driver.generation());
  ASSERT_EQ(restored.archive().size(), driver.archive().size());
  for (int i = 0; i < driver.archive().size(); ++i) {
    EXPECT_EQ(restored.archive().entries()[i].id, driver.archive().entries()[i].id);
    EXPECT_EQ(restored.archive().entries()[i].fitness, driver.archive().entries()[i].fitness);
    EXPECT_EQ(restored.archive().entries()[i].params, driver.archive().entries()[i].params);
  }
  EXPECT_EQ(restored.best_archive().id, driver.best_archive().id);
  ASSERT_EQ(restored.last_elites().size(), driver.last_elites().size());
  EXPECT_EQ(restored.last_elites().back().params, driver.last_elites().back().params);

  const Status wrong = restored.RestoreFrom(state, actor_size + 1);
  EXPECT_EQ(wrong.code(), Status::Code::kCorruption) << wrong.ToString();
  EXPECT_EQ(restored.generation(), driver.generation());  // a failed restore leaves the state as it was
  state.mutable_archive()->Add()->CopyFrom(state.archive(0));
  for (int i = 0; i < 6; ++i) state.add_archive()->CopyFrom(state.archive(0));
  EXPECT_EQ(restored.RestoreFrom(state, actor_size).code(), Status::Code::kCorruption);  // over capacity
}

// What a valid CRC cannot vouch for: a non-finite fitness or parameter, more elites than the population, a
// negative generation. Each is Corruption naming it, and leaves the driver as it was.
TEST(LcerlDriver, ARestoredStateThatDoesNotMakeSenseIsCorruptionNamingWhat) {
  const config::RunConfig config = Config();
  FakePorts ports(config);
  LcerlDriver driver(config, TempDir("state_checks"), &ports);
  ASSERT_TRUE(driver.Run().ok());
  LcerlDriverState good;
  driver.SaveTo(&good);
  const size_t actor_size = ports.rl_params_.size();
  ASSERT_GT(good.archive_size(), 0);
  ASSERT_GT(good.last_elites_size(), 0);
  FakePorts other_ports(config);
  LcerlDriver restored(config, TempDir("state_checks2"), &other_ports);
  auto expect_corruption = [&](LcerlDriverState state, const std::string& what) {
    const Status s = restored.RestoreFrom(state, actor_size);
    EXPECT_EQ(s.code(), Status::Code::kCorruption) << what;
    EXPECT_NE(s.message().find(what), std::string::npos) << s.message();
    EXPECT_EQ(restored.generation(), 0) << "a failed restore changes nothing";
  };
  LcerlDriverState bad = good;
  bad.mutable_archive(0)->set_fitness(std::numeric_limits<double>::infinity());
  expect_corruption(bad, "has fitness inf");
  bad = good;
  bad.mutable_last_elites(0)->set_params(2, std::nanf(""));
  expect_corruption(bad, "parameter 2 is nan");
  bad = good;
  bad.mutable_best_archive()->set_params(0, -std::numeric_limits<float>::infinity());
  expect_corruption(bad, "best archive actor");
  bad = good;
  while (bad.last_elites_size() <= config.lcerl().population_size()) bad.add_last_elites()->CopyFrom(good.last_elites(0));
  expect_corruption(bad, "more than the population");
  bad = good;
  bad.set_generation(-1);
  expect_corruption(bad, "generation -1 is negative");
  EXPECT_TRUE(restored.RestoreFrom(good, actor_size).ok());
}

}  // namespace
}  // namespace lcerl::coordinator
