// CemRlDriver over in-memory ports: CEM-RL's order of calls, pure CEM until j passes gradient_start_steps and then
// the first samples trained with the last generation's step counts, the distribution refitted to the samples as
// evaluated (trained ones included), the mean made the RL actor, the budget cutting a generation, a non-finite
// fitness stopping the run, and the state's round trip.
#include "coordinator/cemrl_driver.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "common/config/config.h"
#include "common/nn/flat_params.h"
#include "common/nn/init.h"
#include "common/rng/lcerl_streams.h"

namespace lcerl::coordinator {
namespace {

constexpr int kEpisodeSteps = 40;

std::string TempDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "cemrl_driver_test_" + std::to_string(getpid()) + "_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

config::RunConfig Config(int64_t budget) {
  config::RunConfig config;
  EXPECT_TRUE(config::ParseRunConfigText("algorithm: CEMRL seed: 5 task { name: \"Hopper-v4\" } budget { counted_steps: " +
                                             std::to_string(budget) + " }",
                                         "test", &config)
                  .ok());
  config::FillDefaults(&config);
  return config;
}

// 4 samples, the first 2 trained once j > gradient_start.
CemRlOptions Options(int64_t gradient_start) {
  CemRlOptions o;
  o.cem.population = 4;
  o.cem.parents = 2;
  o.trained_individuals = 2;
  o.gradient_start_steps = gradient_start;
  return o;
}

// A sample's return is its first parameter x 1000 plus its index; training adds 0.5 to every parameter.
class FakePorts : public DriverPorts {
 public:
  explicit FakePorts(int64_t budget) : budget_(budget) {
    shape_ = nn::ActorShape(3, 2, 1.0f, {4});
    rl_params_.resize(nn::ParamCount(shape_));
    Rng init(11);
    nn::InitPyTorchDefault(shape_, init, rl_params_.data());
  }
  StepCounts Counts() const override { return {counted_, counted_}; }
  const nn::MlpShape& ActorShape() const override { return shape_; }
  bool TrainingDone() const override { return counted_ >= budget_; }
  Status BetweenEpisodes(const Driver&) override {
    calls.push_back("between");
    return Status::OK();
  }
  Status RlPhase() override { ADD_FAILURE() << "not CEM-RL's"; return Status::OK(); }
  Status AwaitRlProgress() override { ADD_FAILURE() << "not CEM-RL's"; return Status::OK(); }
  Status RlActor(DriverActor* actor) override {
    calls.push_back("rl_actor");
    *actor = {-1, 0, rl_params_};
    return Status::OK();
  }
  Status Fitness(uint64_t, const std::vector<float>&, double*) override { ADD_FAILURE() << "not CEM-RL's"; return Status::OK(); }
  Status MakeChildren(uint64_t, const std::vector<float>&, double, std::vector<DriverChild>*) override {
    ADD_FAILURE() << "not CEM-RL's";
    return Status::OK();
  }
  Status ClusterStates(uint64_t, std::vector<float>*) override { ADD_FAILURE() << "not CEM-RL's"; return Status::OK(); }
  Status RunElites(uint64_t, const std::vector<DriverActor>&, const std::vector<uint64_t>&,
                   std::vector<EliteEpisode>*) override {
    ADD_FAILURE() << "CEM-RL's episodes are not trained on";
    return Status::OK();
  }
  Status RunStoredEpisodes(uint64_t generation, const std::vector<DriverActor>& actors,
                           const std::vector<uint64_t>& streams, std::vector<EliteEpisode>* episodes) override {
    calls.push_back("episodes");
    evaluated.push_back({});
    for (size_t e = 0; e < actors.size(); ++e) {
      EXPECT_EQ(streams[e], streams::ChildId(generation, static_cast<int>(actors.size()), static_cast<int>(e)));
      EXPECT_EQ(actors[e].id, static_cast<int64_t>(streams[e]));
      evaluated.back().push_back(actors[e].params);
      if (counted_ >= budget_) break;
      const int64_t steps = std::min<int64_t>(kEpisodeSteps + static_cast<int64_t>(e), budget_ - counted_);
      counted_ += steps;
      const double ret = nan_episode == static_cast<int64_t>(e) ? std::nan("") : actors[e].params[0] * 1000.0 + e;
      episodes->push_back({ret, steps, steps == kEpisodeSteps + static_cast<int64_t>(e)});
    }
    return Status::OK();
  }
  Status TrainActors(uint64_t, int critic_steps, int actor_steps, const std::vector<uint64_t>& streams,
                     std::vector<DriverActor>* actors) override {
    calls.push_back("train");
    trained.push_back({critic_steps, actor_steps, static_cast<int>(actors->size()), counted_});
    EXPECT_EQ(streams.size(), actors->size());
    for (DriverActor& a : *actors)
      for (float& w : a.params) w += 0.5f;
    return Status::OK();
  }
  Status SetRlActor(const std::vector<float>& params) override {
    calls.push_back("set_rl");
    rl_params_ = params;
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
    out->rl = {10, 1};
    out->best_elite = {20, 2};
    return Status::OK();
  }
  RunTotals Totals() const override { return {1.5, 7, 0.5}; }
  void Advance(int64_t steps) { counted_ += steps; }  // as a resumed role's ports start

  struct Training {
    int critic_steps, actor_steps, actors;
    int64_t at;
  };
  std::vector<std::string> calls;
  std::vector<std::vector<std::vector<float>>> evaluated;  // per generation, the samples as evaluated
  std::vector<Training> trained;
  std::vector<DriverActor> champions;
  std::vector<io::GenerationRecord> records;
  std::vector<float> rl_params_;
  int64_t measured = -2;
  int64_t nan_episode = -1;

 private:
  int64_t budget_;
  int64_t counted_ = 0;
  nn::MlpShape shape_;
};

// A generation runs 40 + 41 + 42 + 43 = 166 steps.
constexpr int64_t kGenerationSteps = 166;

TEST(CemRlDriverTest, PureCemUntilTheGradientStartThenTheFirstSamplesTrainedWithTheLastGenerationsSteps) {
  // Gradient steps once j > 200: generations 0 and 1 (j = 0, 166) are pure CEM, 2 and 3 (j = 332, 498) train.
  const config::RunConfig config = Config(4 * kGenerationSteps);
  FakePorts ports(4 * kGenerationSteps);
  CemRlDriver driver(config, Options(200), TempDir("order"), &ports);
  ASSERT_TRUE(driver.Run().ok());
  std::vector<std::string> expected = {"rl_actor"};
  for (int g = 0; g < 4; ++g) {
    expected.push_back("between");
    if (g >= 2) expected.push_back("train");
    expected.insert(expected.end(), {"episodes", "best", "set_rl", "done"});
  }
  expected.insert(expected.end(), {"end", "measure"});
  EXPECT_EQ(ports.calls, expected);
  ASSERT_EQ(ports.trained.size(), 2u);
  for (const FakePorts::Training& t : ports.trained) {
    EXPECT_EQ(t.actors, 2);
    EXPECT_EQ(t.actor_steps, kGenerationSteps) << "the last generation's steps";
    EXPECT_EQ(t.critic_steps, kGenerationSteps / 2) << "shared among the trained samples";
  }
  ASSERT_EQ(ports.records.size(), 4u);
  EXPECT_EQ(ports.records[1].children[0].op, "cem");
  EXPECT_EQ(ports.records[2].children[0].op, "cem+td3");
  EXPECT_EQ(ports.records[2].children[2].op, "cem");
  EXPECT_EQ(ports.records[3].counted_steps, 3 * kGenerationSteps);
  EXPECT_EQ(ports.records[3].counted_steps_end, 4 * kGenerationSteps);
  EXPECT_EQ(ports.measured, ports.champions.back().id);
}

// The whole run replayed by hand on a SepCem: the same samples from the same streams, the trained ones as the
// ports returned them, refitted with the fitness the ports gave; each new mean is the RL actor after its
// generation, and the champion is the first best sample as evaluated.
TEST(CemRlDriverTest, TheDistributionIsRefittedToTheSamplesAsEvaluatedAndItsMeanBecomesTheRlActor) {
  const config::RunConfig config = Config(3 * kGenerationSteps);
  FakePorts ports(3 * kGenerationSteps);
  const std::vector<float> initial = ports.rl_params_;
  const CemRlOptions options = Options(100);
  CemRlDriver driver(config, options, TempDir("refit"), &ports);
  ASSERT_TRUE(driver.Run().ok());
  SepCem replica(initial, options.cem);
  ASSERT_EQ(ports.evaluated.size(), 3u);
  for (uint64_t g = 0; g < 3; ++g) {
    Rng ask = Rng::Stream(5, streams::kCemRlAsk, g);
    std::vector<std::vector<float>> samples = replica.Ask(ask);
    if (g >= 1)  // j = 166 > 100
      for (int i = 0; i < 2; ++i)
        for (float& w : samples[i]) w += 0.5f;
    EXPECT_EQ(ports.evaluated[g], samples) << "generation " << g;
    std::vector<double> fitness;
    int best = 0;
    for (int i = 0; i < 4; ++i) {
      fitness.push_back(samples[i][0] * 1000.0 + i);
      if (fitness[i] > fitness[best]) best = i;
    }
    EXPECT_EQ(ports.champions[g].params, samples[best]) << "generation " << g;
    EXPECT_EQ(ports.champions[g].fitness, fitness[best]);
    replica.Tell(samples, fitness);
  }
  ASSERT_NE(driver.cem(), nullptr);
  EXPECT_EQ(driver.cem()->mean(), replica.mean());
  EXPECT_EQ(driver.cem()->variance(), replica.variance());
  EXPECT_EQ(ports.rl_params_, replica.MeanParams());
  EXPECT_NE(ports.rl_params_, initial);
}

// 1.5 generations: the second is cut in its third episode, with and without gradient steps before it; the cut
// generation is not refitted, and its samples (trained or not) are not the RL actor.
TEST(CemRlDriverTest, TheBudgetEndsAGenerationWithoutARefit) {
  for (const int64_t gradient_start : {int64_t{1000000}, int64_t{0}}) {
    const config::RunConfig config = Config(kGenerationSteps + 100);
    FakePorts ports(kGenerationSteps + 100);
    CemRlDriver driver(config, Options(gradient_start), TempDir("cut"), &ports);
    ASSERT_TRUE(driver.Run().ok());
    ASSERT_EQ(ports.records.size(), 1u);
    EXPECT_EQ(driver.generation(), 1);
    EXPECT_EQ(ports.trained.size(), gradient_start == 0 ? 1u : 0u);
    EXPECT_EQ(std::count(ports.calls.begin(), ports.calls.end(), "set_rl"), 1);
    EXPECT_EQ(driver.output().generations, 1);
    CemRlDriverState state;
    driver.SaveTo(&state);
    EXPECT_EQ(state.generation(), 1) << "the cut generation was counted";
    EXPECT_EQ(std::vector<float>(state.mean().begin(), state.mean().end()), ports.rl_params_)
        << "the mean is the one the last whole generation made the RL actor";
  }
}

TEST(CemRlDriverTest, ANonFiniteFitnessStopsTheRunNamingTheSample) {
  const config::RunConfig config = Config(2 * kGenerationSteps);
  FakePorts ports(2 * kGenerationSteps);
  ports.nan_episode = 2;
  CemRlDriver driver(config, Options(0), TempDir("nan"), &ports);
  const Status s = driver.Run();
  EXPECT_EQ(s.code(), Status::Code::kDiverged) << s.ToString();
  EXPECT_NE(s.message().find("the fitness of sample 2 is nan"), std::string::npos) << s.ToString();
  EXPECT_TRUE(ports.records.empty());
}

// Stopped after two generations and restored into a new driver, the run continues as the uninterrupted one; a state
// that does not fit is refused, naming what is wrong, and leaves the driver as it was.
TEST(CemRlDriverTest, ItsStateRoundTripsAndAStateThatDoesNotFitIsRefused) {
  const CemRlOptions options = Options(100);
  const config::RunConfig whole_config = Config(4 * kGenerationSteps);
  FakePorts whole_ports(4 * kGenerationSteps);
  CemRlDriver whole(whole_config, options, TempDir("whole"), &whole_ports);
  ASSERT_TRUE(whole.Run().ok());

  const config::RunConfig first_config = Config(2 * kGenerationSteps);
  FakePorts first_ports(2 * kGenerationSteps);
  CemRlDriver first(first_config, options, TempDir("first"), &first_ports);
  ASSERT_TRUE(first.Run().ok());
  CemRlDriverState state;
  first.SaveTo(&state);
  EXPECT_EQ(state.generation(), 2);
  EXPECT_EQ(state.last_generation_steps(), kGenerationSteps);

  const size_t size = first_ports.rl_params_.size();
  CemRlDriver resumed(whole_config, options, TempDir("resumed"), &whole_ports);
  auto refused = [&](const std::function<void(CemRlDriverState*)>& edit, const std::string& says) {
    CemRlDriverState bad = state;
    edit(&bad);
    const Status s = resumed.RestoreFrom(bad, size);
    EXPECT_EQ(s.code(), Status::Code::kCorruption) << says;
    EXPECT_NE(s.message().find(says), std::string::npos) << s.ToString();
    EXPECT_EQ(resumed.cem(), nullptr) << "a refused state changed the driver";
  };
  refused([](CemRlDriverState* s) { s->mutable_mean()->RemoveLast(); }, "means and");
  refused([](CemRlDriverState* s) { s->set_variance(3, 0); }, "variance 3 is 0");
  refused([](CemRlDriverState* s) { s->set_mean(1, std::nan("")); }, "mean 1 is nan");
  refused([](CemRlDriverState* s) { s->set_generation(-1); }, "generation -1");
  refused([](CemRlDriverState* s) { s->mutable_champion()->set_fitness(INFINITY); }, "champion has fitness inf");

  FakePorts rest_ports(4 * kGenerationSteps);
  CemRlDriver rest(whole_config, options, TempDir("rest"), &rest_ports);
  ASSERT_TRUE(rest.RestoreFrom(state, size).ok());
  // The rest of the run from j = 332, on ports that have counted that far (a resumed role's).
  FakePorts& p = rest_ports;
  p.Advance(2 * kGenerationSteps);
  ASSERT_TRUE(rest.Run().ok());
  ASSERT_EQ(p.evaluated.size(), 2u);
  EXPECT_EQ(p.evaluated[0], whole_ports.evaluated[2]);
  EXPECT_EQ(p.evaluated[1], whole_ports.evaluated[3]);
  EXPECT_EQ(rest.cem()->mean(), whole.cem()->mean());
  EXPECT_EQ(p.rl_params_, whole_ports.rl_params_);
}

TEST(CemRlDriverTest, BadOptionsAreRefusedNamingTheField) {
  CemRlOptions o = Options(0);
  o.trained_individuals = 5;
  EXPECT_NE(CheckCemRlOptions(o).message().find("trained_individuals"), std::string::npos);
  o = Options(-1);
  EXPECT_NE(CheckCemRlOptions(o).message().find("gradient_start_steps"), std::string::npos);
  o = Options(0);
  o.cem.population = 3;
  EXPECT_FALSE(CheckCemRlOptions(o).ok());
  EXPECT_TRUE(CheckCemRlOptions(Options(0)).ok());
}

}  // namespace
}  // namespace lcerl::coordinator
