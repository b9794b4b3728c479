#include "deploy/reference/reference_runner.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include "common/util/text.h"
#include "common/config/config.h"
#include "common/env/registry.h"
#include "common/io/checkpoint_file.h"
#include "common/io/eval_scalars.h"
#include "common/io/metrics_writer.h"
#include "common/nn/actor_file.h"
#include "common/rng/rng.h"
#include "common/util/test_hooks.h"
#include "deploy/reference/reference_state.pb.h"
#include "coordinator/archive.h"
#include "coordinator/generation_selection.h"
#include "coordinator/late_start_gate.h"
#include "coordinator/output_choice.h"
#include "coordinator/run_records.h"
#include "coordinator/step_accounting.h"
#include "learner/embedded_trainer.h"
#include "learner/evaluation.h"
#include "learner/learner_state.pb.h"
#include "learner/rl_trainer.h"
#include "learner/sgd_mutation.h"
#include "learner/state_sampling.h"
#include "learner/trainer_config.h"
#include "rollout_worker/dopm.h"
#include "rollout_worker/episode_runner.h"
#include "rollout_worker/generation_tasks.h"

namespace lcerl::reference {
namespace {

using Clock = std::chrono::steady_clock;
using coordinator::EpisodeKind;
using coordinator::Num;

constexpr double kProgressSeconds = 5.0;
constexpr char kRole[] = "reference";

// One member of a generation's new population.
struct Child {
  int64_t id = 0;
  const char* op = "";  // "dopm" | "proximal" | "sgd"
  std::vector<float> params;
  double fitness = 0;
  std::optional<rollout_worker::MutationResult> mutation;  // DOPM/proximal details
};

struct Actor {
  int64_t id = -1;
  double fitness = 0;
  std::vector<float> params;
};

void ActorToProto(int64_t id, double fitness, const std::vector<float>& params, int evaluations,
                  ReferenceActor* proto) {
  proto->set_id(id);
  proto->set_fitness(fitness);
  proto->mutable_params()->Assign(params.begin(), params.end());
  proto->set_evaluations(evaluations);
}

Actor ActorFromProto(const ReferenceActor& proto) {
  return {proto.id(), proto.fitness(), std::vector<float>(proto.params().begin(), proto.params().end())};
}

class ReferenceRun {
 public:
  ReferenceRun(const config::RunConfig& config, const std::string& out_dir, bool resume,
               const std::atomic<bool>* stop)
      : config_(config),
        lcerl_(config.lcerl()),
        out_dir_(out_dir),
        resume_(resume),
        stop_(stop),
        budget_(config.budget().counted_steps()),
        gate_(coordinator::LateStartGate::FromConfig(config)),
        steps_(config.budget().counting()) {}

  Status Run();

 private:
  Status Setup();
  // The run's whole state at the top of Algorithm 1's loop; the newest two files kept.
  Status SaveCheckpoint();
  // The newest checkpoint that reads and fits; sets *curve_bytes / *generations_bytes to where the files end.
  Status RestoreNewestCheckpoint(uint64_t* curve_bytes, uint64_t* generations_bytes);
  Status Restore(const ReferenceState& state, const io::CheckpointContents& contents);
  void RlEpisode();
  void Generation();
  // Called after every counted-or-not step batch: curve rows at each multiple of eval.interval_steps reached.
  void MaybeEvaluate();
  void WriteCurveRow(int64_t counted_label);
  void MaybeProgress(const char* phase);
  // One stored, counted (RL or elite) step; returns whether the budget allows another.
  bool OnTrainingStep(const rollout_worker::StepRecord& step, EpisodeKind kind);
  double Fitness(const std::vector<float>& params, uint64_t generation);
  double Seconds() const {
    return resumed_seconds_ + std::chrono::duration<double>(Clock::now() - start_).count();
  }

  const config::RunConfig& config_;
  const config::LcerlConfig& lcerl_;
  std::string out_dir_;
  bool resume_;
  const std::atomic<bool>* stop_;
  int64_t budget_;
  coordinator::LateStartGate gate_;
  coordinator::StepAccounting steps_;

  std::unique_ptr<env::Env> rl_env_, rollout_env_, eval_env_;
  env::TaskSpec spec_;
  std::unique_ptr<learner::RlTrainer> trainer_;
  learner::Td3* td3_ = nullptr;  // trainer_'s
  std::unique_ptr<coordinator::Archive> archive_;
  std::FILE* curve_ = nullptr;
  std::FILE* generations_ = nullptr;
  std::unique_ptr<io::MetricsWriter> metrics_;  // curve rows again, for TensorBoard
  int64_t next_eval_ = 0;
  int64_t last_row_ = -1;
  double last_rl_eval_ = std::nan("");
  double last_best_eval_ = std::nan("");
  Actor best_archive_;       // curve's "best archive actor" (best of the last E without an archive)
  std::vector<Actor> last_elites_;
  int64_t generation_ = 0;
  int64_t next_checkpoint_ = -1;  // counted steps of the next periodic checkpoint; -1 = none
  uint64_t checkpoint_sequence_ = 0;
  double resumed_seconds_ = 0;    // wall time before this process took over the run
  int64_t kill_at_ = -1;          // test hook: SIGKILL at this counted step
  Clock::time_point start_, last_progress_;
  int64_t progress_counted_ = 0;
};

Status ReferenceRun::Setup() {
  const learner::TrainerOptions trainer = learner::TrainerOptionsFromConfig(config_);
  for (auto* env : {&rl_env_, &rollout_env_, &eval_env_}) {
    auto made = env::MakeEnv(trainer.task, trainer.task_options);
    if (!made.ok()) return made.status();
    *env = std::move(*made);
  }
  spec_ = rl_env_->spec();
  auto made = learner::RlTrainer::Create(config_, spec_);
  if (!made.ok()) return made.status();
  trainer_ = std::move(*made);
  td3_ = &trainer_->td3();
  archive_ = std::make_unique<coordinator::Archive>(lcerl_.archive_size());

  const int64_t interval = config_.checkpoint().interval_steps();
  next_checkpoint_ = interval > 0 ? interval : -1;

  std::error_code ec;
  std::filesystem::create_directories(out_dir_, ec);
  if (ec) return Status::IOError(out_dir_ + ": cannot create directory: " + ec.message());
  const std::string curve_path = out_dir_ + "/curve.csv", generations_path = out_dir_ + "/generations.jsonl";
  if (resume_) {
    uint64_t curve_bytes = 0, generations_bytes = 0;
    if (Status s = RestoreNewestCheckpoint(&curve_bytes, &generations_bytes); !s.ok()) return s;
    // Rows and generations after the checkpoint are written again.
    for (auto [path, bytes] : {std::pair{curve_path, curve_bytes}, std::pair{generations_path, generations_bytes}}) {
      // Shorter than the checkpoint says (lost in a crash of the host): resize_file would pad it with zeros.
      const uintmax_t size = std::filesystem::file_size(path, ec);
      if (ec || size < bytes)
        return Status::Corruption(path + ": shorter than the checkpoint recorded (" + std::to_string(bytes) +
                                  " bytes): the run cannot continue from it; start it afresh");
      std::filesystem::resize_file(path, bytes, ec);
      if (ec) return Status::IOError(path + ": cannot cut back to the checkpoint: " + ec.message());
    }
  }
  curve_ = std::fopen(curve_path.c_str(), resume_ ? "a" : "w");
  generations_ = std::fopen(generations_path.c_str(), resume_ ? "a" : "w");
  if (curve_ == nullptr || generations_ == nullptr) return Status::IOError(out_dir_ + ": cannot open output files");
  if (!resume_) std::fputs(coordinator::CurveHeader().c_str(), curve_);
  std::fflush(curve_);  // a reader (lcerl report, lcerl sweep) sees the header from the start
  kill_at_ = TestHookStep("LCERL_TEST_REFERENCE_KILL_AT_STEP");
  auto metrics = io::MetricsWriter::Open(out_dir_, "reference");
  if (!metrics.ok()) return metrics.status();
  metrics_ = std::move(*metrics);
  return Status::OK();
}

Status ReferenceRun::SaveCheckpoint() {
  ReferenceState state;
  std::vector<io::CheckpointBlob> blobs;
  trainer_->SaveTo(state.mutable_trainer(), &blobs);
  state.set_counted_steps(steps_.counted_steps());
  state.set_total_env_steps(steps_.total_env_steps());
  state.set_generation(generation_);
  for (const coordinator::ArchiveEntry& e : archive_->entries())
    ActorToProto(e.id, e.fitness, e.params, e.evaluations, state.add_archive());
  if (best_archive_.id >= 0)
    ActorToProto(best_archive_.id, best_archive_.fitness, best_archive_.params, 1, state.mutable_best_archive());
  for (const Actor& a : last_elites_) ActorToProto(a.id, a.fitness, a.params, 1, state.add_last_elites());
  state.set_next_eval_step(next_eval_);
  state.set_last_row_step(last_row_);
  state.set_last_rl_eval(last_rl_eval_);
  state.set_last_best_eval(last_best_eval_);
  state.set_wall_seconds(Seconds());
  // On disk before the checkpoint that records their lengths.
  if (std::fflush(curve_) != 0 || std::fflush(generations_) != 0 || fsync(fileno(curve_)) != 0 ||
      fsync(fileno(generations_)) != 0)
    return Status::IOError(out_dir_ + ": cannot flush curve.csv / generations.jsonl");
  state.set_curve_bytes(static_cast<uint64_t>(std::ftell(curve_)));
  state.set_generations_bytes(static_cast<uint64_t>(std::ftell(generations_)));
  state.set_next_checkpoint_step(next_checkpoint_);
  io::CheckpointHeader header;
  header.set_role(kRole);
  header.set_sequence(++checkpoint_sequence_);
  header.set_counted_steps(steps_.counted_steps());
  header.set_config_text(config::DefiningConfigText(config_));
  const std::string dir = out_dir_ + "/checkpoints";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::IOError(dir + ": cannot create: " + ec.message());
  if (Status s = io::WriteCheckpointFile(io::CheckpointPath(dir, kRole, checkpoint_sequence_), header, state, blobs);
      !s.ok())
    return s;
  io::PruneCheckpoints(dir, kRole, 2);
  return Status::OK();
}

Status ReferenceRun::RestoreNewestCheckpoint(uint64_t* curve_bytes, uint64_t* generations_bytes) {
  const std::string dir = out_dir_ + "/checkpoints";
  const std::vector<uint64_t> sequences = io::ListCheckpoints(dir, kRole);
  const std::string config_text = config::DefiningConfigText(config_);
  for (auto it = sequences.rbegin(); it != sequences.rend(); ++it) {
    const std::string path = io::CheckpointPath(dir, kRole, *it);
    ReferenceState state;
    auto contents = io::ReadCheckpointState(path, kRole, *it, config_text, &state, config::NormalizeDefiningConfigText);
    Status s = contents.status();
    if (s.ok()) s = Restore(state, *contents).WithContext(path);
    if (!s.ok()) {
      spdlog::error("{}; trying the previous checkpoint", s.ToString());
      continue;
    }
    checkpoint_sequence_ = *it;
    *curve_bytes = state.curve_bytes();
    *generations_bytes = state.generations_bytes();
    spdlog::info("resumed from checkpoint {} at counted step {}", *it, state.counted_steps());
    return Status::OK();
  }
  return Status::NotFound(dir + ": no reference checkpoint that reads");
}

Status ReferenceRun::Restore(const ReferenceState& state, const io::CheckpointContents& contents) {
  if (Status s = trainer_->RestoreFrom(state.trainer(), contents); !s.ok()) return s;
  const size_t actor_size = td3_->actor().size();
  auto check = [actor_size](const ReferenceActor& a) {
    return a.params_size() == static_cast<int>(actor_size)
               ? Status::OK()
               : Status::Corruption("actor " + std::to_string(a.id()) + " has " + std::to_string(a.params_size()) +
                                    " parameters, the network " + std::to_string(actor_size));
  };
  archive_ = std::make_unique<coordinator::Archive>(lcerl_.archive_size());
  if (state.archive_size() > lcerl_.archive_size())
    return Status::Corruption("archive of " + std::to_string(state.archive_size()) + " entries, capacity " +
                              std::to_string(lcerl_.archive_size()));
  for (const ReferenceActor& a : state.archive()) {
    if (Status s = check(a); !s.ok()) return s;
    coordinator::ArchiveEntry entry{a.id(), a.fitness(), {a.params().begin(), a.params().end()}};
    entry.evaluations = std::max(1, a.evaluations());
    archive_->Insert(std::move(entry));  // within capacity: nothing evicted, order kept
  }
  best_archive_ = Actor{};
  if (state.has_best_archive()) {
    if (Status s = check(state.best_archive()); !s.ok()) return s;
    best_archive_ = ActorFromProto(state.best_archive());
  }
  last_elites_.clear();
  for (const ReferenceActor& a : state.last_elites()) {
    if (Status s = check(a); !s.ok()) return s;
    last_elites_.push_back(ActorFromProto(a));
  }
  steps_.Restore(state.counted_steps(), state.total_env_steps());
  generation_ = state.generation();
  next_eval_ = state.next_eval_step();
  last_row_ = state.last_row_step();
  last_rl_eval_ = state.last_rl_eval();
  last_best_eval_ = state.last_best_eval();
  resumed_seconds_ = state.wall_seconds();
  next_checkpoint_ = state.next_checkpoint_step();
  return Status::OK();
}

void ReferenceRun::WriteCurveRow(int64_t counted_label) {
  const uint64_t eval_seed = config_.seed() + static_cast<uint64_t>(config_.eval().seed_offset());
  const int episodes = config_.eval().episodes();
  const learner::Policy rl = [this](const float* obs, float* action) { td3_->Act(obs, action); };
  const learner::EvalResult rl_eval = learner::EvaluatePolicy(*eval_env_, rl, eval_seed, episodes);
  last_rl_eval_ = rl_eval.return_mean;
  coordinator::CurveRow row;
  row.counted_steps = counted_label;
  row.total_env_steps = steps_.total_env_steps();
  row.wall_seconds = Seconds();
  row.rl_return_mean = rl_eval.return_mean;
  row.rl_return_std = rl_eval.return_std;
  if (best_archive_.id >= 0) {
    rollout_worker::ActorPolicy actor(td3_->actor_shape(), best_archive_.params.data(), spec_);
    const learner::Policy best = [&actor](const float* obs, float* action) { actor(obs, action); };
    const learner::EvalResult best_eval = learner::EvaluatePolicy(*eval_env_, best, eval_seed, episodes);
    last_best_eval_ = best_eval.return_mean;
    row.has_best_archive = true;
    row.best_archive_return_mean = best_eval.return_mean;
    row.best_archive_return_std = best_eval.return_std;
  }
  std::fputs(coordinator::CurveLine(row).c_str(), curve_);
  std::fflush(curve_);
  const io::EvalPoint point{row.rl_return_mean, row.rl_return_std,
                            row.has_best_archive ? row.best_archive_return_mean : NAN,
                            row.has_best_archive ? row.best_archive_return_std : NAN, row.total_env_steps,
                            row.wall_seconds};
  // Metrics are for watching; a full disk shows in curve.csv's own writes, so a failure here only warns.
  std::vector<io::Scalar> scalars = io::EvalScalars(point);
  if (td3_->updates() > 0)
    io::AppendLearnerScalars(td3_->updates(), trainer_->last_critic_loss(), trainer_->last_mean_q(), &scalars);
  if (Status s = metrics_->Write(counted_label, scalars); !s.ok()) spdlog::warn("{}", s.ToString());
  last_row_ = counted_label;
}

void ReferenceRun::MaybeEvaluate() {
  // A fitness batch (EVERY_STEP mode) can pass several multiples at once: one row for each, labelled by the
  // multiple, evaluated now.
  while (steps_.counted_steps() >= next_eval_ && next_eval_ <= budget_) {
    WriteCurveRow(next_eval_);
    next_eval_ += config_.eval().interval_steps();
  }
}

void ReferenceRun::MaybeProgress(const char* phase) {
  const Clock::time_point now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_progress_).count();
  if (since < kProgressSeconds) return;
  const int64_t counted = steps_.counted_steps();
  const double rate = (counted - progress_counted_) / since;
  spdlog::info("LCERL {} seed {}: {} counted {}/{} ({:.1f}%), total env steps {}, {:.0f} counted steps/s, "
               "generation {}, last eval rl {:.1f} best-archive {:.1f}, ETA {}",
               spec_.name, config_.seed(), phase, counted, budget_, 100.0 * counted / budget_,
               steps_.total_env_steps(), rate, generation_, last_rl_eval_, last_best_eval_,
               FormatDuration((budget_ - counted) / std::max(rate, 1e-9)));
  last_progress_ = now;
  progress_counted_ = counted;
}

bool ReferenceRun::OnTrainingStep(const rollout_worker::StepRecord& step, EpisodeKind kind) {
  steps_.Record(kind, 1);
  if (steps_.counted_steps() == kill_at_) std::raise(SIGKILL);  // a crash mid-episode, for the resume tests
  // Algorithm 1 lines 7 and 31: one update per stored transition, after the random warm-up.
  trainer_->Train(step.obs, step.action, step.reward, step.next_obs, step.terminated, kind == EpisodeKind::kRl,
                  steps_.counted_steps());
  MaybeEvaluate();
  MaybeProgress(kind == EpisodeKind::kRl ? (steps_.counted_steps() < trainer_->start_steps() ? "warm-up" : "rl")
                                         : "elites");
  return steps_.counted_steps() < budget_;
}

void ReferenceRun::RlEpisode() {
  const rollout_worker::ActionFn act = [this](const float* obs, float* action) {
    trainer_->RlAction(steps_.counted_steps(), obs, action);
  };
  rollout_worker::RunEpisode(*rl_env_, trainer_->rl_reset_rng(), act, [this](const rollout_worker::StepRecord& step) {
    return OnTrainingStep(step, EpisodeKind::kRl);
  });
}

// Every fitness evaluation of generation g starts from the same initial states (stream "fitness-reset", g), so
// f_before and the candidates are compared on common random numbers [R].
double ReferenceRun::Fitness(const std::vector<float>& params, uint64_t generation) {
  int64_t env_steps = 0;
  const double f = rollout_worker::GenerationFitness(*rollout_env_, td3_->actor_shape(), params.data(),
                                                     config_.seed(), generation, lcerl_.fitness_episodes(),
                                                     &env_steps);
  steps_.Record(EpisodeKind::kFitness, env_steps);
  MaybeEvaluate();
  return f;
}

void ReferenceRun::Generation() {
  const uint64_t seed = config_.seed();
  const uint64_t g = static_cast<uint64_t>(generation_);
  const int n = lcerl_.population_size();
  const nn::MlpShape& actor_shape = td3_->actor_shape();
  const int64_t counted_start = steps_.counted_steps(), total_start = steps_.total_env_steps();

  // Step 1: f_before of the current RL actor.
  const std::vector<float> parent = td3_->actor();
  const double f_before = Fitness(parent, g);

  // Step 2: the new population; even i proximal (DOPM or the ablation), odd i SGD (Algorithm 1 lines 11-18).
  const rollout_worker::MutationOptions mutation = rollout_worker::MutationOptionsFromConfig(lcerl_);
  const learner::SgdMutationOptions sgd = learner::SgdMutationOptionsFromConfig(lcerl_);
  std::vector<Child> population(n);
  for (int i = 0; i < n; ++i) {
    const uint64_t task_id = g * static_cast<uint64_t>(n) + static_cast<uint64_t>(i);
    Child& child = population[i];
    child.id = static_cast<int64_t>(task_id);
    if (i % 2 == 0) {
      Rng state_rng = Rng::Stream(seed, "sensitivity-states", task_id);
      const std::vector<float> states = learner::SampleStates(trainer_->personal(), lcerl_.sensitivity_states(),
                                                              /*with_replacement=*/false, state_rng);
      child.mutation = rollout_worker::MutateChild(
          actor_shape, parent, states, f_before, mutation, seed, task_id,
          [this, g](const std::vector<float>& params) { return Fitness(params, g); });
      child.op = lcerl_.mutation() == config::DOPM ? "dopm" : "proximal";
      child.params = child.mutation->params;
      child.fitness = child.mutation->fitness;
    } else {
      child.op = "sgd";
      child.params = parent;
      Rng sgd_rng = Rng::Stream(seed, "sgd-mutation", task_id);
      learner::SgdMutate(actor_shape, td3_->critic_shape(), td3_->critic(0), trainer_->replay(), sgd, sgd_rng,
                         &child.params, &td3_->lanes());
      child.fitness = Fitness(child.params, g);
    }
    MaybeProgress("mutation");
  }

  // Steps 3-4: archive insertion, clustering selection E_K, then E = E_K + top of the population.
  std::vector<float> cluster_states;
  if (lcerl_.clustering()) {
    Rng state_rng = Rng::Stream(seed, "cluster-states", g);
    cluster_states =
        learner::SampleStates(trainer_->replay(), lcerl_.cluster_states(), /*with_replacement=*/false, state_rng);
  }
  std::vector<coordinator::PopulationMember> members;
  for (const Child& c : population) members.push_back({c.id, c.fitness, &c.params});
  const coordinator::GenerationSelection selection =
      coordinator::SelectGeneration(lcerl_, actor_shape, members, cluster_states, seed, g, archive_.get());
  const std::vector<int64_t>& elites = selection.elites;

  // Step 5: each elite's noise-free episode, stored and trained on step by step, in E's order.
  last_elites_.clear();
  for (int64_t id : elites) {
    Actor actor;
    actor.id = id;
    auto in_population = std::find_if(population.begin(), population.end(), [id](const Child& c) { return c.id == id; });
    if (in_population != population.end()) {
      actor.fitness = in_population->fitness;
      actor.params = in_population->params;
    } else {
      const coordinator::ArchiveEntry* entry = archive_->Find(id);
      actor.fitness = entry->fitness;
      actor.params = entry->params;
    }
    last_elites_.push_back(std::move(actor));
  }
  std::vector<double> elite_returns;
  std::vector<int64_t> elite_steps;
  const double elite_noise_std = lcerl_.elite_exploration_noise() * spec_.action_high.at(0);
  for (size_t e = 0; e < last_elites_.size() && steps_.counted_steps() < budget_; ++e) {
    rollout_worker::ActorPolicy policy(actor_shape, last_elites_[e].params.data(), spec_);
    const uint64_t elite_task = g * static_cast<uint64_t>(n) + e;
    Rng reset_rng = Rng::Stream(seed, "elite-reset", elite_task);
    Rng noise_rng = Rng::Stream(seed, "elite-noise", elite_task);
    const rollout_worker::EpisodeResult episode = rollout_worker::RunEpisode(
        *rollout_env_, reset_rng,
        [&](const float* obs, float* action) {
          policy(obs, action);
          if (elite_noise_std <= 0) return;  // Algorithm 1 line 28: the elite as it is
          for (int i = 0; i < spec_.action_dim; ++i) {
            const double noisy = action[i] + noise_rng.Normal(0.0, elite_noise_std);
            action[i] = static_cast<float>(std::clamp(noisy, spec_.action_low[i], spec_.action_high[i]));
          }
        },
        [this](const rollout_worker::StepRecord& step) { return OnTrainingStep(step, EpisodeKind::kElite); });
    elite_returns.push_back(episode.episode_return);
    elite_steps.push_back(episode.steps);
    // A whole elite episode is one more evaluation of an archive entry (an episode the budget cut is not).
    if (lcerl_.archive_reevaluation() && !episode.stopped && archive_->AddEvaluation(last_elites_[e].id, episode.episode_return))
      last_elites_[e].fitness = archive_->Find(last_elites_[e].id)->fitness;
  }

  // The curve's best archive actor: the archive's best, or (no archive) the best of this E.
  if (lcerl_.clustering()) {
    const coordinator::ArchiveEntry* best = archive_->Best();
    best_archive_ = {best->id, best->fitness, best->params};
  } else {
    const Actor* best = nullptr;
    for (const Actor& a : last_elites_) {
      if (best == nullptr || coordinator::BetterActor(a.fitness, a.id, best->fitness, best->id)) best = &a;
    }
    if (best != nullptr) best_archive_ = *best;
  }

  coordinator::GenerationRecord record;
  record.generation = generation_;
  record.counted_steps = counted_start;
  record.total_env_steps = total_start;
  record.counted_steps_end = steps_.counted_steps();
  record.total_env_steps_end = steps_.total_env_steps();
  record.f_before = f_before;
  for (const Child& c : population) {
    coordinator::ChildRecord child;
    child.id = c.id;
    child.op = c.op;
    if (c.mutation) {
      child.mutated = true;
      child.winner = rollout_worker::MutationWinnerName(c.mutation->winner);
      for (const rollout_worker::MutationRound& r : c.mutation->rounds)
        child.rounds.push_back({r.sigma, r.alpha, r.f_plus, r.f_minus});
    }
    child.fitness = c.fitness;
    record.children.push_back(std::move(child));
  }
  for (const coordinator::ArchiveEntry& e : archive_->entries()) record.archive.push_back({e.id, e.fitness});
  record.assignment = selection.assignment;
  record.evicted = selection.evicted;
  record.archive_elites = selection.archive_elites;
  record.elites = elites;
  record.elite_returns = elite_returns;
  record.elite_steps = elite_steps;
  const std::string json = coordinator::GenerationJson(record);
  std::fputs(json.c_str(), generations_);
  std::fflush(generations_);
  ++generation_;
}

Status ReferenceRun::Run() {
  if (Status s = Setup(); !s.ok()) return s;
  start_ = last_progress_ = Clock::now();
  progress_counted_ = steps_.counted_steps();
  spdlog::info("LCERL reference run: {} seed {}, budget {} counted steps ({}), EA from j = {}{}{}", spec_.name,
               config_.seed(), budget_, config::StepCounting_Name(steps_.mode()), gate_.late_start_step(),
               gate_.early_stop_step() >= 0 ? " until j = " + std::to_string(gate_.early_stop_step()) : "",
               resume_ ? ", resumed at j = " + std::to_string(steps_.counted_steps()) : "");
  if (!resume_) MaybeEvaluate();  // the row at j = 0
  while (steps_.counted_steps() < budget_) {
    // Checkpoints go here, between two RL episodes: no episode is under way and every curve row is written.
    const int64_t j = steps_.counted_steps();
    const bool stopping = stop_ != nullptr && stop_->load();
    if (stopping || (next_checkpoint_ > 0 && j >= next_checkpoint_)) {
      if (!stopping || j >= next_checkpoint_) {
        const int64_t interval = config_.checkpoint().interval_steps();
        if (interval > 0) next_checkpoint_ = (j / interval + 1) * interval;
      }
      const Status saved = SaveCheckpoint();
      if (saved.ok()) spdlog::info("checkpoint {} at counted step {}", checkpoint_sequence_, j);
      else spdlog::error("checkpoint {} not taken: {}", checkpoint_sequence_, saved.ToString());
      if (stopping) {
        std::fclose(curve_);
        std::fclose(generations_);
        if (!saved.ok()) return Status::Cancelled("stopped at counted step " + std::to_string(j) + " without a checkpoint");
        return Status::Cancelled("stopped at counted step " + std::to_string(j) + "; checkpoint " +
                                 std::to_string(checkpoint_sequence_) + " continues it (lcerl train --resume)");
      }
    }
    RlEpisode();
    if (steps_.counted_steps() < budget_ && gate_.IsOpen(steps_.counted_steps())) Generation();
  }
  if (last_row_ != budget_) WriteCurveRow(budget_);
  std::fclose(curve_);
  std::fclose(generations_);

  // Output (Algorithm 1 lines 37-38): the RL actor or the best-fitness actor of the last E, by fresh evaluations.
  const uint64_t eval_seed = config_.seed() + static_cast<uint64_t>(config_.eval().seed_offset());
  const int episodes = lcerl_.final_eval_episodes();
  const learner::Policy rl = [this](const float* obs, float* action) { td3_->Act(obs, action); };
  const learner::EvalResult rl_eval = learner::EvaluatePolicy(*eval_env_, rl, eval_seed, episodes);
  const Actor* best_elite = nullptr;
  for (const Actor& a : last_elites_) {
    if (best_elite == nullptr || coordinator::BetterActor(a.fitness, a.id, best_elite->fitness, best_elite->id)) {
      best_elite = &a;
    }
  }
  learner::EvalResult elite_eval;
  if (best_elite != nullptr) {
    rollout_worker::ActorPolicy actor(td3_->actor_shape(), best_elite->params.data(), spec_);
    const learner::Policy policy = [&actor](const float* obs, float* action) { actor(obs, action); };
    elite_eval = learner::EvaluatePolicy(*eval_env_, policy, eval_seed, episodes);
  }
  const coordinator::OutputActor choice =
      coordinator::ChooseOutput(rl_eval.return_mean, best_elite != nullptr, elite_eval.return_mean);
  const std::vector<float>& output =
      choice == coordinator::OutputActor::kBestElite ? best_elite->params : td3_->actor();
  if (Status s = nn::SaveActor(out_dir_ + "/final_actor.pb", td3_->actor_shape(), output.data()); !s.ok()) return s;
  if (best_archive_.id >= 0)  // the service writes the same file (coordinator_service.cc, Finish)
    if (Status s = nn::SaveActor(out_dir_ + "/best_archive_actor.pb", td3_->actor_shape(), best_archive_.params.data());
        !s.ok())
      return s;
  coordinator::OutputRecord out;
  out.output = coordinator::OutputActorName(choice);
  out.rl_return_mean = rl_eval.return_mean;
  out.rl_return_std = rl_eval.return_std;
  out.has_best_elite = best_elite != nullptr;
  if (best_elite != nullptr) {
    out.best_elite_id = best_elite->id;
    out.best_elite_return_mean = elite_eval.return_mean;
    out.best_elite_return_std = elite_eval.return_std;
  }
  out.counted_steps = steps_.counted_steps();
  out.total_env_steps = steps_.total_env_steps();
  out.generations = generation_;
  out.counting = config::StepCounting_Name(steps_.mode());
  out.wall_seconds = Seconds();
  out.updates = trainer_->td3().updates();
  out.update_seconds = trainer_->update_seconds();
  const std::string summary = coordinator::OutputJson(out);
  if (Status s = WriteTextFileAtomically(out_dir_ + "/output.json", summary); !s.ok()) return s;
  spdlog::info("LCERL {} seed {}: done in {}, {} generations, {} counted / {} total env steps, output {} "
               "(rl {:.1f}, best elite {:.1f})",
               spec_.name, config_.seed(), FormatDuration(Seconds()), generation_, steps_.counted_steps(),
               steps_.total_env_steps(), coordinator::OutputActorName(choice), rl_eval.return_mean,
               elite_eval.return_mean);
  return Status::OK();
}

}  // namespace

Status RunReference(const config::RunConfig& config, const std::string& out_dir, bool resume,
                    const std::atomic<bool>* stop) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return Status::IOError(out_dir + ": cannot create directory: " + ec.message());
  // A resume keeps the config.pbtxt it was started with (its defining fields are what the checkpoint checks).
  if (!resume)
    if (Status s = WriteTextFileAtomically(out_dir + "/config.pbtxt", config::EffectiveConfigText(config)); !s.ok()) return s;
  if (config.algorithm() != config::LCERL) {
    // TD3/DDPG: no EA, so the embedded trainer is Algorithm 1 without lines 10-35.
    if (!resume)
      if (Status s = WriteTextFileAtomically(out_dir + "/generations.jsonl", ""); !s.ok()) return s;
    learner::TrainerOptions options = learner::TrainerOptionsFromConfig(config);
    options.resume = resume;
    options.stop = stop;
    return learner::TrainEmbedded(options, out_dir);
  }
  ReferenceRun run(config, out_dir, resume, stop);
  return run.Run();
}

}  // namespace lcerl::reference
