// ErlDriver over in-memory ports: ERL's order of calls, the fitness as the mean of each individual's episodes, the
// epoch applied as its plan says, the RL actor's synchronisation into the worst slot, the budget cutting a
// generation, the output, and a non-finite fitness stopping the run.
#include "coordinator/erl_driver.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <filesystem>
#include <string>
#include <vector>

#include "common/config/config.h"
#include "common/io/run_records.h"
#include "common/nn/actor_file.h"
#include "common/nn/flat_params.h"
#include "common/nn/init.h"
#include "common/rng/lcerl_streams.h"
#include "tests/support/run_files.h"

namespace lcerl::coordinator {
namespace {

constexpr int kEpisodeSteps = 40;
constexpr int kRlSteps = 100;

std::string TempDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "erl_driver_test_" + std::to_string(getpid()) + "_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

config::RunConfig Config(int64_t budget) {
  config::RunConfig config;
  EXPECT_TRUE(config::ParseRunConfigText("algorithm: TD3 seed: 5 task { name: \"Hopper-v4\" } budget { counted_steps: " +
                                             std::to_string(budget) + " }",
                                         "test", &config)
                  .ok());
  config::FillDefaults(&config);
  return config;
}

ErlOptions Options(int population, int episodes, int sync_period) {
  ErlOptions o;
  o.population_size = population;
  o.episodes_per_actor = episodes;
  o.sync_period = sync_period;
  o.epoch.elites = 1;
  return o;
}

// An episode's return: the actor's first parameter x 1000 plus the episode's index within its actor, so that the
// tests know every fitness (the mean adds (k - 1) / 2).
class FakePorts : public DriverPorts {
 public:
  FakePorts(int64_t budget, int episodes_per_actor) : budget_(budget), k_(episodes_per_actor) {
    shape_ = nn::ActorShape(3, 2, 1.0f, {4});
    rl_params_.assign(nn::ParamCount(shape_), 0.25f);
  }
  StepCounts Counts() const override { return {counted_, counted_}; }
  const nn::MlpShape& ActorShape() const override { return shape_; }
  bool TrainingDone() const override { return counted_ >= budget_; }
  Status BetweenEpisodes(const Driver& driver) override {
    calls.push_back("between");
    EXPECT_EQ(driver.generation(), static_cast<int64_t>(records.size()));
    return Status::OK();
  }
  Status RlPhase() override {
    calls.push_back("rl");
    counted_ = std::min(budget_, counted_ + kRlSteps);
    rl_params_[0] += 1.0f;  // it learns: each RL actor differs from the one before
    return Status::OK();
  }
  Status AwaitRlProgress() override { ADD_FAILURE() << "not ERL's"; return Status::OK(); }
  Status RlActor(DriverActor* actor) override {
    calls.push_back("rl_actor");
    *actor = {-1, 0, rl_params_};
    return Status::OK();
  }
  Status Fitness(uint64_t, const std::vector<float>&, double*) override { ADD_FAILURE() << "not ERL's"; return Status::OK(); }
  Status MakeChildren(uint64_t, const std::vector<float>&, double, std::vector<DriverChild>*) override {
    ADD_FAILURE() << "not ERL's";
    return Status::OK();
  }
  Status ClusterStates(uint64_t, std::vector<float>*) override { ADD_FAILURE() << "not ERL's"; return Status::OK(); }
  Status RunElites(uint64_t generation, const std::vector<DriverActor>& actors, const std::vector<uint64_t>& streams,
                   std::vector<EliteEpisode>* episodes) override {
    calls.push_back("episodes");
    populations_seen.push_back({});
    EXPECT_EQ(streams.size(), actors.size());
    for (size_t e = 0; e < actors.size(); ++e) {
      EXPECT_EQ(streams[e], streams::ChildId(generation, static_cast<int>(actors.size()), static_cast<int>(e)));
      if (e % k_ == 0) populations_seen.back().push_back(actors[e].params);
      else EXPECT_EQ(actors[e].params, actors[e - 1].params) << "an individual's episodes come together";
      if (counted_ >= budget_) break;
      const int64_t steps = std::min<int64_t>(kEpisodeSteps, budget_ - counted_);
      counted_ += steps;
      const double ret = nan_episode == static_cast<int64_t>(e) ? std::nan("")
                                                                : actors[e].params[0] * 1000.0 + static_cast<double>(e % k_);
      episodes->push_back({ret, steps, steps == kEpisodeSteps});
    }
    return Status::OK();
  }
  void BestArchiveChanged(const DriverActor& best) override {
    calls.push_back("best");
    champions.push_back(best);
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
    measured = best_elite ? best_elite->id : -1;
    out->rl_params = rl_params_;
    out->rl = {rl_return, 1};
    out->best_elite = {elite_return, 2};
    return Status::OK();
  }
  RunTotals Totals() const override { return {1.5, 7, 0.5}; }

  std::vector<std::string> calls;
  std::vector<std::vector<std::vector<float>>> populations_seen;  // per generation, one entry per individual
  std::vector<DriverActor> champions;
  std::vector<io::GenerationRecord> records;
  std::vector<float> rl_params_;
  int64_t measured = -2;
  double rl_return = 10, elite_return = 20;
  int64_t nan_episode = -1;

 private:
  int64_t budget_, k_;
  int64_t counted_ = 0;
  nn::MlpShape shape_;
};

// The first parameter of each initial individual, as the driver makes them.
std::vector<std::vector<float>> InitialPopulation(const nn::MlpShape& shape, uint64_t seed, int n) {
  std::vector<std::vector<float>> pop;
  for (int i = 0; i < n; ++i) {
    Rng rng = Rng::Stream(seed, streams::kErlPopulation, static_cast<uint64_t>(i));
    pop.emplace_back(nn::ParamCount(shape));
    nn::InitPyTorchDefault(shape, rng, pop.back().data());
  }
  return pop;
}

TEST(ErlDriverTest, EachGenerationEvaluatesTheWholePopulationThenTheEpochThenTheRlEpisode) {
  // 3 generations of 4 x 2 x 40 + 100 = 420 steps; a sync after the second (period 2).
  const config::RunConfig config = Config(3 * 420);
  FakePorts ports(3 * 420, 2);
  ErlDriver driver(config, Options(4, 2, 2), TempDir("order"), &ports);
  ASSERT_TRUE(driver.Run().ok());
  const std::vector<std::string> generation = {"between", "episodes", "best", "rl"};
  std::vector<std::string> expected;
  for (int g = 0; g < 3; ++g) {
    expected.insert(expected.end(), generation.begin(), generation.end());
    if (g == 1) expected.push_back("rl_actor");
    expected.push_back("done");
  }
  expected.insert(expected.end(), {"end", "measure"});
  EXPECT_EQ(ports.calls, expected);
  ASSERT_EQ(ports.records.size(), 3u);
  EXPECT_EQ(ports.populations_seen[0], InitialPopulation(ports.ActorShape(), 5, 4)) << "initial population";
}

TEST(ErlDriverTest, FitnessIsTheMeanOfAnIndividualsEpisodesAndTheChampionIsTheBest) {
  const config::RunConfig config = Config(420);
  FakePorts ports(420, 2);
  ErlDriver driver(config, Options(4, 2, 100), TempDir("fitness"), &ports);
  ASSERT_TRUE(driver.Run().ok());
  ASSERT_EQ(ports.records.size(), 1u);
  const io::GenerationRecord& r = ports.records[0];
  ASSERT_EQ(r.children.size(), 4u);
  int best = 0;
  for (int slot = 0; slot < 4; ++slot) {
    const double expected = ports.populations_seen[0][slot][0] * 1000.0 + 0.5;  // episodes 0 and 1
    EXPECT_NEAR(r.children[slot].fitness, expected, 1e-9);
    EXPECT_EQ(r.children[slot].op, "initial");
    if (expected > r.children[best].fitness) best = slot;
  }
  ASSERT_EQ(ports.champions.size(), 1u);
  EXPECT_EQ(ports.champions[0].id, best);
  EXPECT_EQ(ports.champions[0].params, ports.populations_seen[0][best]);
  EXPECT_EQ(r.elites, std::vector<int64_t>{best});
  EXPECT_EQ(r.elite_returns.size(), 8u);
  EXPECT_EQ(r.counted_steps, 0);
  EXPECT_EQ(r.counted_steps_end, 420);
}

TEST(ErlDriverTest, TheNextPopulationIsThePlanAppliedAndTheRlActorReplacesTheWorst) {
  const config::RunConfig config = Config(2 * 420);
  for (bool sync : {false, true}) {
    FakePorts ports(2 * 420, 2);
    ErlDriver driver(config, Options(4, 2, sync ? 1 : 100), TempDir("epoch"), &ports);
    ASSERT_TRUE(driver.Run().ok());
    ASSERT_EQ(ports.populations_seen.size(), 2u);
    // Generation 0's plan, applied by hand to what generation 0 evaluated.
    std::vector<double> fitness;
    for (const auto& c : ports.records[0].children) fitness.push_back(c.fitness);
    std::vector<std::vector<float>> expected = ports.populations_seen[0];
    Rng plan_rng = Rng::Stream(5, streams::kErlEpoch, 0);
    ErlEpochOptions epoch;
    epoch.elites = 1;
    const ErlEpochPlan plan = PlanErlEpoch(fitness, epoch, plan_rng);
    ApplyErlEpoch(plan, ports.ActorShape(), ErlMutationOptions{},
                  [](uint64_t i) { return Rng::Stream(5, streams::kErlCrossover, i); },
                  [](uint64_t s) { return Rng::Stream(5, streams::kErlMutation, s); }, &expected);
    if (sync) {
      const int worst = static_cast<int>(std::min_element(fitness.begin(), fitness.end()) - fitness.begin());
      std::vector<float> rl(expected[0].size(), 0.25f);
      rl[0] = 1.25f;  // after generation 0's RL episode
      expected[worst] = rl;
      EXPECT_EQ(ports.records[1].children[worst].op, "rl_sync");
    }
    EXPECT_EQ(ports.populations_seen[1], expected) << (sync ? "with" : "without") << " the sync";
    if (!sync) {
      for (const auto& c : plan.elite_copies) EXPECT_EQ(ports.records[1].children[c.to].op, "elite_copy");
    }
  }
}

TEST(ErlDriverTest, TheBudgetEndsAGenerationMidEvaluationAndTheLastChampionIsTheCandidateOutput) {
  // One whole generation (420) and 3 episodes of the next.
  const config::RunConfig config = Config(420 + 3 * kEpisodeSteps);
  FakePorts ports(420 + 3 * kEpisodeSteps, 2);
  ports.elite_return = 30;  // above the RL actor's 10: the champion is the output
  const std::string out = TempDir("budget");
  ErlDriver driver(config, Options(4, 2, 100), out, &ports);
  ASSERT_TRUE(driver.Run().ok());
  EXPECT_EQ(ports.records.size(), 1u) << "the cut generation has no record";
  EXPECT_EQ(driver.generation(), 1);
  EXPECT_EQ(ports.measured, ports.champions[0].id);
  auto output = io::ParseOutputJson(testing::ReadFile(out + "/output.json"), "output.json");
  ASSERT_TRUE(output.ok()) << output.status().ToString();
  EXPECT_EQ(output->output, "best_elite");
  EXPECT_EQ(output->best_elite_id, ports.champions[0].id);
  EXPECT_EQ(output->counted_steps, 420 + 3 * kEpisodeSteps);
  EXPECT_EQ(output->generations, 1);
  auto final_actor = nn::LoadActor(out + "/final_actor.pb");
  ASSERT_TRUE(final_actor.ok()) << final_actor.status().ToString();
  EXPECT_EQ(final_actor->params, ports.champions[0].params);
}

TEST(ErlDriverTest, ANonFiniteFitnessStopsTheRunNamingTheIndividual) {
  const config::RunConfig config = Config(3 * 420);
  FakePorts ports(3 * 420, 1);
  ports.nan_episode = 2;
  ErlDriver driver(config, Options(4, 1, 1), TempDir("nan"), &ports);
  const Status s = driver.Run();
  EXPECT_EQ(s.code(), Status::Code::kDiverged) << s.ToString();
  EXPECT_NE(s.ToString().find("individual 2"), std::string::npos) << s.ToString();
  EXPECT_NE(s.ToString().find("generation 0"), std::string::npos) << s.ToString();
}

// ERL's code lets the RL actor overwrite the champion's fresh copy when that went into the worst slot; PDERL's
// guard (sync_spares_champion) puts it into the next slot. A seed where the copy lands in the worst slot:
TEST(ErlDriverTest, TheSyncSparesTheChampionsCopyOnlyWhenAsked) {
  bool found = false;
  for (uint64_t seed = 0; seed < 200 && !found; ++seed) {
    for (bool spare : {false, true}) {
      config::RunConfig config = Config(2 * 420);
      config.set_seed(seed);
      FakePorts ports(2 * 420, 2);
      ErlOptions options = Options(4, 2, 1);
      options.sync_spares_champion = spare;
      ErlDriver driver(config, options, TempDir("spare"), &ports);
      ASSERT_TRUE(driver.Run().ok());
      std::vector<double> fitness;
      for (const auto& c : ports.records[0].children) fitness.push_back(c.fitness);
      Rng plan_rng = Rng::Stream(seed, streams::kErlEpoch, 0);
      const ErlEpochPlan plan = PlanErlEpoch(fitness, options.epoch, plan_rng);
      const int worst = static_cast<int>(std::min_element(fitness.begin(), fitness.end()) - fitness.begin());
      if (plan.champion != worst) break;  // not the case under test: the next seed
      found = true;
      const std::vector<float>& rl_slot = ports.populations_seen[1][spare ? (worst + 1) % 4 : worst];
      EXPECT_EQ(rl_slot[0], 1.25f) << "the RL actor after one episode, spare " << spare;
      if (spare) {
        EXPECT_EQ(ports.populations_seen[1][worst], ports.champions[0].params) << "the champion's copy";
      }
    }
  }
  EXPECT_TRUE(found) << "no seed in 0-199 put the champion's copy into the worst slot";
}

TEST(ErlDriverTest, ItsStateRoundTripsAndAStateThatDoesNotFitIsRefused) {
  const config::RunConfig config = Config(2 * 420);
  FakePorts ports(2 * 420, 1);
  ErlDriver driver(config, Options(4, 1, 1), TempDir("state"), &ports);
  ASSERT_TRUE(driver.Run().ok());
  ErlDriverState state;
  driver.SaveTo(&state);
  const size_t actor_size = driver.population()[0].size();
  ErlDriver restored(config, Options(4, 1, 1), TempDir("state2"), &ports);
  ASSERT_TRUE(restored.RestoreFrom(state, actor_size).ok());
  EXPECT_EQ(restored.population(), driver.population());
  EXPECT_EQ(restored.origins(), driver.origins());
  EXPECT_EQ(restored.generation(), driver.generation());
  EXPECT_EQ(restored.best_archive().params, driver.best_archive().params);
  auto refused = [&](ErlDriverState bad, const std::string& says) {
    ErlDriver target(config, Options(4, 1, 1), TempDir("state3"), &ports);
    const Status s = target.RestoreFrom(bad, actor_size);
    EXPECT_EQ(s.code(), Status::Code::kCorruption) << says;
    EXPECT_NE(s.ToString().find(says), std::string::npos) << s.ToString();
    EXPECT_TRUE(target.population().empty()) << "a refused state changes nothing";
  };
  ErlDriverState bad = state;
  bad.mutable_population()->RemoveLast();
  refused(bad, "3 individuals");
  bad = state;
  bad.mutable_population(2)->set_params(5, std::nanf(""));
  refused(bad, "individual 2: parameter 5 is nan");
  bad = state;
  bad.mutable_population(1)->mutable_params()->RemoveLast();
  refused(bad, "individual 1 has");
  bad = state;
  bad.set_generation(-1);
  refused(bad, "generation -1");
  bad = state;
  bad.mutable_champion()->set_fitness(std::numeric_limits<double>::infinity());
  refused(bad, "champion has fitness");
}

TEST(ErlDriverTest, BadOptionsAreRefusedNamingTheField) {
  ErlOptions o = Options(4, 0, 1);
  EXPECT_NE(CheckErlOptions(o).ToString().find("episodes_per_actor"), std::string::npos);
  o = Options(4, 1, 0);
  EXPECT_NE(CheckErlOptions(o).ToString().find("sync_period"), std::string::npos);
  o = Options(4, 1, 1);
  o.epoch.elites = 3;  // more than half: elitism could run out of slots for the copies
  EXPECT_NE(CheckErlOptions(o).ToString().find("elites"), std::string::npos);
  o.epoch.elites = 2;
  EXPECT_TRUE(CheckErlOptions(o).ok());
  EXPECT_TRUE(CheckErlOptions(Options(4, 1, 1)).ok());
}

}  // namespace
}  // namespace lcerl::coordinator
