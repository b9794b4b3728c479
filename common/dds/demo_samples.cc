#include "common/dds/demo_samples.h"

#include <cstring>

#include "common/dds/validate.h"
#include "common/dds/vocabulary.h"
#include "common/rng/rng.h"

namespace lcerl::dds {
namespace {

std::vector<float> RandomFloats(Rng& rng, uint64_t n, double low = -1.0, double high = 1.0) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.Uniform(low, high));
  return v;
}

template <typename T>
uint64_t ChecksumBytes(const std::vector<T>& values) {
  uint64_t h = 0xCBF29CE484222325ull;
  const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
  for (size_t i = 0; i < values.size() * sizeof(T); ++i) {
    h ^= bytes[i];
    h *= 0x100000001B3ull;
  }
  return h;
}

}  // namespace

uint64_t Checksum(const std::vector<float>& values) { return ChecksumBytes(values); }
uint64_t Checksum(const std::vector<double>& values) { return ChecksumBytes(values); }

msg::ActorWeights DemoActorWeights(const std::string& run_id, uint64_t index, std::vector<uint32_t> layer_sizes) {
  Rng rng = Rng::Stream(index, "demo/ActorWeights");
  msg::ActorWeights m;
  m.run_id(run_id);
  m.actor_id(index);
  m.version(index);
  m.origin(std::string(origin::kSynthetic));
  m.parent_id(-1);
  m.layout_version(1);
  m.max_action(1.0f);
  m.parameters(RandomFloats(rng, ParameterCount(layer_sizes), -0.1, 0.1));
  m.layer_sizes(std::move(layer_sizes));
  return m;
}

msg::TransitionBatch DemoTransitionBatch(const std::string& run_id, uint64_t index, uint32_t count, uint32_t obs_dim,
                                         uint32_t act_dim) {
  Rng rng = Rng::Stream(index, "demo/TransitionBatch");
  msg::TransitionBatch m;
  m.run_id(run_id);
  m.worker_id("demo");
  m.actor_id(1);
  m.task_id(index / 16);
  m.sequence_number(index);
  m.first_step(static_cast<uint32_t>((index % 16) * count));
  m.episode_end(index % 2 == 1);
  m.obs_dim(obs_dim);
  m.act_dim(act_dim);
  m.count(count);
  m.obs(RandomFloats(rng, uint64_t{count} * obs_dim, -5, 5));
  m.actions(RandomFloats(rng, uint64_t{count} * act_dim));
  m.rewards(RandomFloats(rng, count, -1, 4));
  m.next_obs(RandomFloats(rng, uint64_t{count} * obs_dim, -5, 5));
  std::vector<bool> terminated(count, false), truncated(count, false);
  if (index % 2 == 1) terminated.back() = true;
  m.terminated(terminated);
  m.truncated(truncated);
  return m;
}

msg::Task DemoTask(const std::string& run_id, uint64_t index) {
  Rng rng = Rng::Stream(index, "demo/Task");
  msg::Task m;
  m.run_id(run_id);
  m.task_id(index + 1);
  m.kind(std::string(task_kind::kMutate));
  m.generation(static_cast<uint32_t>(index));
  m.seed(index * 7 + 1);
  m.episodes(1);
  const msg::ActorWeights actor = DemoActorWeights(run_id, index, {11, 64, 64, 3});
  m.actor_id(actor.actor_id());
  m.actor_version(actor.version());
  m.actor_origin(actor.origin());
  m.actor_parent_id(actor.parent_id());
  m.actor_layout_version(actor.layout_version());
  m.actor_layer_sizes(actor.layer_sizes());
  m.actor_max_action(actor.max_action());
  m.actor_parameters(actor.parameters());
  m.mutation(std::string(mutation::kDopm));
  m.sigma(0.01);
  m.f_before(1000.0 + static_cast<double>(index));
  m.state_count(32);
  m.states(RandomFloats(rng, 32 * 11, -2, 2));
  return m;
}

msg::TaskResult DemoTaskResult(const std::string& run_id, uint64_t index) {
  msg::TaskResult m;
  m.run_id(run_id);
  m.task_id(index + 1);
  m.worker_id("demo");
  m.ok(true);
  m.fitness(1234.5 + static_cast<double>(index));
  m.episode_returns({1234.5 + static_cast<double>(index)});
  m.env_steps(1000);
  m.evaluations(2);
  m.mutation_winner("minus");
  m.round_sigma({0.01});
  m.round_alpha({0.5});
  m.round_f_plus({1200.0});
  m.round_f_minus({1234.5 + static_cast<double>(index)});
  const msg::ActorWeights child = DemoActorWeights(run_id, index + 1000, {11, 64, 64, 3});
  m.actor_id(child.actor_id());
  m.actor_origin(std::string(origin::kDopm));
  m.actor_parent_id(static_cast<int64_t>(index));
  m.actor_layout_version(child.layout_version());
  m.actor_layer_sizes(child.layer_sizes());
  m.actor_max_action(child.max_action());
  m.actor_parameters(child.parameters());
  return m;
}

msg::StateSampleRequest DemoStateSampleRequest(const std::string& run_id, uint64_t index) {
  msg::StateSampleRequest m;
  m.run_id(run_id);
  m.request_id(index + 1);
  m.source(std::string(index % 2 ? state_source::kPersonal : state_source::kReplay));
  m.count(index % 2 ? 256 : 1024);
  m.seed(index);
  m.without_replacement(index % 2 == 1);
  m.stream(index % 2 ? "sensitivity-states" : "cluster-states");
  return m;
}

msg::StateSampleReply DemoStateSampleReply(const std::string& run_id, uint64_t index) {
  Rng rng = Rng::Stream(index, "demo/StateSampleReply");
  msg::StateSampleReply m;
  m.run_id(run_id);
  m.request_id(index + 1);
  m.obs_dim(17);
  m.count(1024);
  m.states(RandomFloats(rng, 1024 * 17, -5, 5));
  return m;
}

msg::SgdChildRequest DemoSgdChildRequest(const std::string& run_id, uint64_t index) {
  msg::SgdChildRequest m;
  m.run_id(run_id);
  m.request_id(index + 1);
  m.child_actor_id(100 + index);
  m.seed(index);
  m.steps(100);
  return m;
}

msg::LearnerCommand DemoLearnerCommand(const std::string& run_id, uint64_t index) {
  msg::LearnerCommand m;
  m.run_id(run_id);
  m.command_id(index + 1);
  m.kind(std::string(learner_command::kElites));
  m.generation(static_cast<uint32_t>(index));
  m.elite_task_ids({10 * index + 1, 10 * index + 2, 10 * index + 3});
  return m;
}

msg::LearnerReport DemoLearnerReport(const std::string& run_id, uint64_t index) {
  msg::LearnerReport m;
  m.run_id(run_id);
  m.command_id(index + 1);
  m.counted_steps(25000 + 1000 * index);
  m.updates(1000 * index);
  m.actor_version(index);
  m.eval_steps({25000});
  m.eval_counted_steps({25000});
  m.eval_return_mean({312.5});
  m.eval_return_std({12.25});
  m.elite_steps({1000, 250, 1000});
  return m;
}

msg::RunControl DemoRunControl(const std::string& run_id, uint64_t index) {
  msg::RunControl m;
  m.run_id(run_id);
  m.command_id(index + 1);
  m.command(std::string(control::kCheckpoint));
  m.issuer("demo");
  return m;
}

msg::LearnerStatus DemoLearnerStatus(const std::string& run_id, uint64_t index) {
  msg::LearnerStatus m;
  m.run_id(run_id);
  m.process_id("demo-learner");
  m.updates(1000 * index);
  m.env_steps(1000 * index + 25000);
  m.critic_loss(0.25);
  m.actor_loss(-42.5);
  m.mean_q(42.5);
  m.buffer_size(50000);
  m.actor_version(index);
  m.updates_per_second(450.0);
  m.transitions_rejected(0);
  return m;
}

msg::WorkerStatus DemoWorkerStatus(const std::string& run_id, uint64_t index) {
  msg::WorkerStatus m;
  m.run_id(run_id);
  m.worker_id("demo-worker");
  m.host("localhost");
  m.env_steps(5000 * index);
  m.tasks_running(1);
  m.tasks_done(index);
  m.env_steps_per_second(8000.0);
  m.transition_readers(1);  // a worker whose transitions reach the learner, as far as it knows
  return m;
}

msg::CoordinatorStatus DemoCoordinatorStatus(const std::string& run_id, uint64_t index) {
  msg::CoordinatorStatus m;
  m.run_id(run_id);
  m.process_id("demo-coordinator");
  m.phase("evolution");
  m.counted_steps(200000 + 1000 * index);
  m.total_env_steps(500000 + 3000 * index);
  m.budget_steps(1000000);
  m.generation(static_cast<uint32_t>(index));
  m.best_fitness(3000.0 + static_cast<double>(index));
  m.archive_size(20);
  m.archive_min_fitness(1500.0);
  m.archive_mean_fitness(2500.0);
  m.archive_max_fitness(3000.0 + static_cast<double>(index));
  m.last_eval_return(2900.0);
  m.workers_alive(4);
  return m;
}

}  // namespace lcerl::dds
