// The run configuration: every default is the spec's, every kind of mistake gets an error naming the
// file and the field, and the shipped configs load.
#include "common/config/config.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "tests/support/paths.h"

namespace lcerl::config {
namespace {

TEST(ConfigTest, DefaultsMatchTheSpec) {
  auto loaded = LoadRunConfig("", {});
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  const RunConfig& c = *loaded;
  EXPECT_EQ(c.seed(), 0u);
  EXPECT_EQ(c.algorithm(), LCERL);
  EXPECT_EQ(c.task().name(), "Hopper-v4");
  EXPECT_EQ(c.task().max_episode_steps(), 1000);
  // TD3 (Table III, sfujim/TD3)
  EXPECT_EQ(c.td3().hidden_width(), 256);
  EXPECT_EQ(c.td3().hidden_layers(), 2);
  EXPECT_DOUBLE_EQ(c.td3().actor_lr(), 3e-4);
  EXPECT_DOUBLE_EQ(c.td3().critic_lr(), 3e-4);
  EXPECT_DOUBLE_EQ(c.td3().gamma(), 0.99);
  EXPECT_DOUBLE_EQ(c.td3().tau(), 0.005);
  EXPECT_EQ(c.td3().batch_size(), 256);
  EXPECT_DOUBLE_EQ(c.td3().policy_noise(), 0.2);
  EXPECT_DOUBLE_EQ(c.td3().noise_clip(), 0.5);
  EXPECT_EQ(c.td3().policy_delay(), 2);
  EXPECT_DOUBLE_EQ(c.td3().exploration_noise(), 0.1);
  EXPECT_EQ(c.td3().start_steps(), 25000);
  EXPECT_EQ(c.td3().replay_capacity(), 1000000);
  // LCERL (Table II and the spec's [R] choices)
  EXPECT_DOUBLE_EQ(c.lcerl().delta(), 0.2);
  EXPECT_TRUE(c.lcerl().late_start());
  EXPECT_DOUBLE_EQ(c.lcerl().early_stop_fraction(), 0.0);
  EXPECT_EQ(c.lcerl().population_size(), 10);
  EXPECT_EQ(c.lcerl().clusters(), 4);
  EXPECT_EQ(c.lcerl().archive_size(), 20);
  EXPECT_TRUE(c.lcerl().clustering());
  EXPECT_EQ(c.lcerl().cluster_states(), 1024);
  EXPECT_EQ(c.lcerl().mutation(), DOPM);
  EXPECT_DOUBLE_EQ(c.lcerl().mutation_sigma(), 0.01);
  EXPECT_DOUBLE_EQ(c.lcerl().secondary_sigma_factor(), 1.5);
  EXPECT_EQ(c.lcerl().sensitivity_states(), 256);
  EXPECT_EQ(c.lcerl().personal_buffer(), 8000);
  EXPECT_EQ(c.lcerl().sgd_steps(), 100);
  EXPECT_DOUBLE_EQ(c.lcerl().sgd_lr(), 3e-4);
  EXPECT_EQ(c.lcerl().sgd_batch(), 256);
  EXPECT_EQ(c.lcerl().fitness_episodes(), 1);
  EXPECT_EQ(c.lcerl().final_eval_episodes(), 10);
  // Budget, evaluation, service
  EXPECT_EQ(c.budget().counted_steps(), 1000000);
  EXPECT_EQ(c.budget().counting(), PAPER_LITERAL);
  EXPECT_EQ(c.eval().interval_steps(), 5000);
  EXPECT_EQ(c.eval().episodes(), 10);
  EXPECT_EQ(c.eval().seed_offset(), 100);
  EXPECT_EQ(c.service().mode(), LOCKSTEP);
  EXPECT_NE(c.dds().domain(), 0) << "domain 0 may carry traffic that is not ours";
  EXPECT_EQ(c.dds().socket_buffer_bytes(), 4 << 20);
  EXPECT_EQ(c.checkpoint().interval_steps(), 50000);
}

TEST(ConfigTest, EffectiveConfigShowsDefaultsButKeepsTaskOptionsUnset) {
  const std::string text = EffectiveConfigText(RunConfig());
  EXPECT_NE(text.find("population_size: 10"), std::string::npos) << text;
  EXPECT_NE(text.find("name: \"Hopper-v4\""), std::string::npos);
  EXPECT_NE(text.find("counting: PAPER_LITERAL"), std::string::npos);
  EXPECT_EQ(text.find("reset_noise_scale"), std::string::npos) << "unset = the task's own v4 default";
  RunConfig reparsed;
  ASSERT_TRUE(ParseRunConfigText(text, "printed", &reparsed).ok());
  EXPECT_EQ(EffectiveConfigText(reparsed), text);
}

TEST(ConfigTest, OverridesSetScalarsAndEnums) {
  auto c = LoadRunConfig("", {"task.name=Walker2d-v4", "budget.counting=EVERY_STEP", "lcerl.delta=0.1",
                              "seed=7", "td3.start_steps=1000", "lcerl.late_start=false", "output_dir=\"x y\""});
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->task().name(), "Walker2d-v4");
  EXPECT_EQ(c->budget().counting(), EVERY_STEP);
  EXPECT_DOUBLE_EQ(c->lcerl().delta(), 0.1);
  EXPECT_EQ(c->seed(), 7u);
  EXPECT_EQ(c->td3().start_steps(), 1000);
  EXPECT_FALSE(c->lcerl().late_start());
  EXPECT_EQ(c->output_dir(), "x y");
}

void ExpectError(const StatusOr<RunConfig>& c, const std::vector<std::string>& parts) {
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), Status::Code::kInvalidArgument) << c.status().ToString();
  for (const std::string& part : parts)
    EXPECT_NE(c.status().message().find(part), std::string::npos) << "'" << part << "' not in: " << c.status().message();
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / (name + "-" + std::to_string(getpid()))).string();
  std::ofstream(path) << text;
  return path;
}

TEST(ConfigTest, InvalidConfigsNameFileFieldAndProblem) {
  const std::string unknown_field = WriteTemp("unknown.pbtxt", "seed: 1\nlcerl { populaton_size: 3 }\n");
  ExpectError(LoadRunConfig(unknown_field, {}), {unknown_field + ":2:", "populaton_size"});
  const std::string unknown_task = WriteTemp("task.pbtxt", "task { name: \"Hoper-v4\" }\n");
  ExpectError(LoadRunConfig(unknown_task, {}), {unknown_task, "task.name", "Hoper-v4", "Hopper-v4"});
  const std::string negative = WriteTemp("neg.pbtxt", "td3 { batch_size: -5 }\n");
  ExpectError(LoadRunConfig(negative, {}), {negative, "td3.batch_size", "-5"});
  const std::string k_above_n = WriteTemp("kn.pbtxt", "lcerl { population_size: 4 clusters: 6 }\n");
  ExpectError(LoadRunConfig(k_above_n, {}), {k_above_n, "lcerl.clusters", "K must be <="});
  const std::string wrong_type = WriteTemp("type.pbtxt", "budget { counted_steps: \"many\" }\n");
  ExpectError(LoadRunConfig(wrong_type, {}), {wrong_type, "counted_steps"});
  ExpectError(LoadRunConfig("", {"lcerl.delta=1.5"}), {"lcerl.delta", "[0, 1]"});
  ExpectError(LoadRunConfig("", {"budget.counting=SOMETIMES"}), {"budget.counting", "PAPER_LITERAL|EVERY_STEP"});
  ExpectError(LoadRunConfig("", {"service.side_thread=MAYBE"}), {"service.side_thread", "SIDE_THREAD_AUTO"});
  ExpectError(LoadRunConfig("", {"service.worker_idle_exit_seconds=-1"}), {"service.worker_idle_exit_seconds", ">= 0"});
  ExpectError(LoadRunConfig("", {"service.task_timeout_seconds=0"}), {"service.task_timeout_seconds", "> 0"});
  ExpectError(LoadRunConfig("", {"service.task_timeout_seconds=inf"}), {"service.task_timeout_seconds"});
  ExpectError(LoadRunConfig("", {"service.wait_warning_seconds=0"}), {"service.wait_warning_seconds", "(0, 86400]"});
  ExpectError(LoadRunConfig("", {"service.wait_warning_seconds=inf"}), {"service.wait_warning_seconds"});
  ExpectError(LoadRunConfig("", {"service.rejoin_seconds=-1"}), {"service.rejoin_seconds", "[0, 86400]", "-1"});
  ExpectError(LoadRunConfig("", {"service.rejoin_seconds=nan"}), {"service.rejoin_seconds"});
  ExpectError(LoadRunConfig("", {"service.reachability_wait_seconds=3601"}),
              {"service.reachability_wait_seconds", "[0, 3600]", "3601"});
  ExpectError(LoadRunConfig("", {"service.reachability_wait_seconds=-1"}), {"service.reachability_wait_seconds", "-1"});
  ExpectError(LoadRunConfig("", {"service.reachability_wait_seconds=nan"}), {"service.reachability_wait_seconds"});
  ExpectError(LoadRunConfig("", {"sac.alpha_lr=0"}), {"sac.alpha_lr", "> 0"});
  ExpectError(LoadRunConfig("", {"sac.initial_alpha=-1"}), {"sac.initial_alpha", "> 0", "-1"});
  ExpectError(LoadRunConfig("", {"sac.log_std_min=3"}), {"sac.log_std_min", "< sac.log_std_max (2)", "3"});
  ExpectError(LoadRunConfig("", {"sac.log_std_max=1e300"}), {"sac.log_std_max", "[-100, 20]"});
  ExpectError(LoadRunConfig("", {"sac.target_entropy=nan"}), {"sac.target_entropy", "finite"});
  EXPECT_TRUE(LoadRunConfig("", {"algorithm=SAC", "sac.target_entropy=-1.5", "sac.auto_alpha=false"}).ok());
  ExpectError(LoadRunConfig("", {"erl.population_size=1"}), {"erl.population_size", "1"});
  ExpectError(LoadRunConfig("", {"erl.elite_fraction=1"}), {"erl.elite_fraction", "[0, 1)"});
  ExpectError(LoadRunConfig("", {"erl.episodes_per_actor=0"}), {"erl.episodes_per_actor"});
  ExpectError(LoadRunConfig("", {"erl.sync_period=0"}), {"erl.sync_period", "> 0"});
  ExpectError(LoadRunConfig("", {"erl.mutation_probability=1.5"}), {"erl.mutation_probability", "1.5"});
  ExpectError(LoadRunConfig("", {"erl.super_mutation_probability=0.6", "erl.reset_probability=0.6"}),
              {"erl.reset_probability", "<= 1"});
  ExpectError(LoadRunConfig("", {"erl.learner=SAC"}), {"erl.learner", "TD3 or DDPG", "SAC"});
  ExpectError(LoadRunConfig("", {"erl.weight_limit=0"}), {"erl.weight_limit", "(0, the largest float]"});
  ExpectError(LoadRunConfig("", {"erl.weight_limit=1e39"}), {"erl.weight_limit", "1e+39"});
  ExpectError(LoadRunConfig("", {"erl.elite_fraction=0.6"}), {"erl.elite_fraction", "6 elites of 10", "at most half"});
  ExpectError(LoadRunConfig("", {"erl.episodes_per_actor=101"}), {"erl.episodes_per_actor", "101"});
  EXPECT_TRUE(LoadRunConfig("", {"erl.elite_fraction=0.5"}).ok());
  EXPECT_TRUE(LoadRunConfig("", {"algorithm=ERL", "erl.learner=TD3", "erl.elite_fraction=0"}).ok());
  ExpectError(LoadRunConfig("", {"service.elite_window=129"}), {"service.elite_window", "129"});
  ExpectError(LoadRunConfig("", {"service.elite_window=0"}), {"service.elite_window"});
  ExpectError(LoadRunConfig("", {"cemrl.population_size=7"}), {"cemrl.population_size", "even", "7"});
  ExpectError(LoadRunConfig("", {"cemrl.trained_individuals=11"}), {"cemrl.trained_individuals", "11"});
  ExpectError(LoadRunConfig("", {"cemrl.parents=0"}), {"cemrl.parents"});
  ExpectError(LoadRunConfig("", {"cemrl.initial_variance=0"}), {"cemrl.initial_variance", "positive"});
  ExpectError(LoadRunConfig("", {"cemrl.damping_limit=inf"}), {"cemrl.damping_limit", "finite"});
  ExpectError(LoadRunConfig("", {"cemrl.damping_decay=1"}), {"cemrl.damping_decay", "[0, 1)"});
  ExpectError(LoadRunConfig("", {"cemrl.gradient_start_steps=-1"}), {"cemrl.gradient_start_steps", ">= 0"});
  EXPECT_TRUE(LoadRunConfig("", {"algorithm=CEMRL", "cemrl.trained_individuals=0"}).ok());
  ExpectError(LoadRunConfig("", {"lcerl.nope=1"}), {"lcerl.nope", "no field 'nope'"});
  ExpectError(LoadRunConfig("", {"seed=-1"}), {"seed", "negative"});
  ExpectError(LoadRunConfig("", {"dds.discovery_server=localhost"}), {"dds.discovery_server", "HOST:PORT"});
  ExpectError(LoadRunConfig("", {"dds.domain=999"}), {"dds.domain", "999"});
  ExpectError(LoadRunConfig("", {"dds.xml_profile=/nonexistent/profile.xml"}),
              {"dds.xml_profile", "/nonexistent/profile.xml", "not a readable file"});
  ExpectError(LoadRunConfig("", {"dds.xml_profile=" + std::filesystem::temp_directory_path().string()}),
              {"dds.xml_profile", "not a readable file"});
  ExpectError(LoadRunConfig("", {"service.update_to_data_ratio=-1"}), {"service.update_to_data_ratio", "(0, 1000]"});
  ExpectError(LoadRunConfig("", {"service.update_to_data_ratio=0"}), {"service.update_to_data_ratio"});
  ExpectError(LoadRunConfig("", {"service.update_to_data_ratio=1001"}), {"service.update_to_data_ratio"});
  const std::string profile = WriteTemp("profile.xml", "<dds/>\n");
  EXPECT_TRUE(LoadRunConfig("", {"dds.xml_profile=" + profile, "service.update_to_data_ratio=0.25"}).ok());
  ExpectError(LoadRunConfig("", {"task.use_contact_forces=true"}), {"task.use_contact_forces", "Ant-v4"});
  ExpectError(LoadRunConfig("", {"td3"}), {"a.b.c=VALUE"});
  ExpectError(LoadRunConfig(std::filesystem::temp_directory_path().string(), {}), {"a directory, not a config file"});
  // A binary file's bytes are not echoed: the quoted line is printable.
  const std::string binary = WriteTemp("binary.pbtxt", std::string("\x1b[2J\x01\x02garbage{", 11));
  auto garbled = LoadRunConfig(binary, {});
  ASSERT_FALSE(garbled.ok());
  EXPECT_EQ(garbled.status().message().find('\x1b'), std::string::npos) << garbled.status().message();
  auto missing = LoadRunConfig("/nonexistent/run.pbtxt", {});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("/nonexistent/run.pbtxt"), std::string::npos);
}

// No run can use a NaN or infinite number: every floating-point field, nested ones too, is refused by name, so
// the divergence it would cause later never starts.
TEST(ConfigTest, NonFiniteNumbersAreRefusedNamingTheField) {
  ExpectError(LoadRunConfig("", {"td3.actor_lr=inf"}), {"td3.actor_lr", "finite", "inf"});
  ExpectError(LoadRunConfig("", {"task.healthy_reward=nan"}), {"task.healthy_reward", "finite", "nan"});
  ExpectError(LoadRunConfig("", {"task.forward_reward_weight=-inf"}), {"task.forward_reward_weight", "-inf"});
  ExpectError(LoadRunConfig("", {"task.reset_noise_scale=inf"}), {"task.reset_noise_scale", "finite"});
  ExpectError(LoadRunConfig("", {"lcerl.mutation_sigma=inf"}), {"lcerl.mutation_sigma", "finite"});
  ExpectError(LoadRunConfig("", {"lcerl.sgd_lr=nan"}), {"lcerl.sgd_lr", "finite"});
  ExpectError(LoadRunConfig("", {"task.name=MEMG-v0", "task.memg.reset_soc_high=nan"}),
              {"task.memg.reset_soc_high", "finite"});
  EXPECT_TRUE(LoadRunConfig("", {"td3.actor_lr=1e-3", "task.healthy_reward=2.5"}).ok());
}

// Sizes past any run this learner can do are typos: refused with the limit, not an allocation failure later.
TEST(ConfigTest, SizesPastTheLimitsAreRefusedWithTheLimit) {
  ExpectError(LoadRunConfig("", {"td3.hidden_width=2000000000"}), {"td3.hidden_width", "16384", "2000000000"});
  ExpectError(LoadRunConfig("", {"td3.hidden_layers=100000"}), {"td3.hidden_layers", "[1, 64]"});
  ExpectError(LoadRunConfig("", {"eval.episodes=2147483647"}), {"eval.episodes", "1000000"});
  ExpectError(LoadRunConfig("", {"budget.counted_steps=9223372036854775807"}), {"budget.counted_steps"});
  ExpectError(LoadRunConfig("", {"td3.batch_size=0"}), {"td3.batch_size"});
  // A value just outside a range is shown as given, not rounded into it.
  ExpectError(LoadRunConfig("", {"lcerl.delta=1.0000001"}), {"lcerl.delta", "got 1.0000001"});
}

TEST(ConfigTest, RunIdIsSharedByProcessesOfOneRunAndDiffersBetweenRuns) {
  auto a = LoadRunConfig("", {"service.workers=4", "dds.domain=7"});
  auto b = LoadRunConfig("", {"service.workers=1"});
  auto other_seed = LoadRunConfig("", {"seed=1"});
  auto named = LoadRunConfig("", {"run_id=my-run"});
  ASSERT_TRUE(a.ok() && b.ok() && other_seed.ok() && named.ok());
  EXPECT_EQ(EffectiveRunId(*a), EffectiveRunId(*b));
  EXPECT_NE(EffectiveRunId(*a), EffectiveRunId(*other_seed));
  EXPECT_EQ(EffectiveRunId(*named), "my-run");
  EXPECT_EQ(EffectiveRunId(*a).rfind("run-", 0), 0u);
}

// The elite episodes' noise, one rule for both runners: LCERL's field; ERL and CEM-RL evaluate noise-free whatever
// the field says.
TEST(ConfigTest, EliteExplorationNoiseIsLcerlsFieldAndZeroForTheOtherPopulations) {
  for (const auto& [algorithm, noise] : {std::pair{"LCERL", 0.1}, std::pair{"ERL", 0.0}, std::pair{"CEMRL", 0.0}}) {
    auto c = LoadRunConfig("", {std::string("algorithm=") + algorithm, "lcerl.elite_exploration_noise=0.1"});
    ASSERT_TRUE(c.ok()) << c.status().ToString();
    EXPECT_EQ(EliteExplorationNoise(*c), noise) << algorithm;
  }
}

TEST(ConfigTest, ShippedConfigsLoadAndValidate) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::SourcePath("deploy/configs"))) {
    if (entry.path().extension() != ".pbtxt") continue;
    auto c = LoadRunConfig(entry.path().string(), {});
    EXPECT_TRUE(c.ok()) << c.status().ToString();
    ++count;
  }
  EXPECT_GE(count, 3);
}

}  // namespace
}  // namespace lcerl::config
