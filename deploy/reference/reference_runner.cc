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


#include "common/util/text.h"
#include "common/config/config.h"
#include "common/env/registry.h"
#include "common/io/checkpoint_file.h"
#include "common/io/eval_scalars.h"
#include "common/io/metrics_writer.h"
#include "common/io/record_file.h"
#include "common/nn/actor_file.h"
#include "common/rng/rng.h"
#include "common/util/test_hooks.h"
#include "deploy/reference/reference_state.pb.h"
#include "coordinator/cemrl_driver.h"
#include "coordinator/erl_driver.h"
#include "coordinator/lcerl_driver.h"
#include "common/rng/lcerl_streams.h"
#include "common/io/run_records.h"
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
using coordinator::DriverActor;
using coordinator::EpisodeKind;

constexpr double kProgressSeconds = 5.0;
constexpr char kRole[] = "reference";

// Algorithm 1 in one process: the driver's ports (coordinator/lcerl_driver.h) over an in-process trainer and envs.
class ReferenceRun : public coordinator::DriverPorts {
 public:
  ReferenceRun(const config::RunConfig& config, const std::string& out_dir, bool resume,
               const std::atomic<bool>* stop)
      : config_(config),
        lcerl_(config.lcerl()),
        out_dir_(out_dir),
        resume_(resume),
        stop_(stop),
        budget_(config.budget().counted_steps()),
        steps_(config.budget().counting()),
        driver_(config, out_dir, this) {
    if (config.algorithm() == config::ERL)
      erl_ = std::make_unique<coordinator::ErlDriver>(config, coordinator::ErlOptionsFromConfig(config.erl()), out_dir,
                                                      this);
    if (config.algorithm() == config::CEMRL)
      cemrl_ = std::make_unique<coordinator::CemRlDriver>(config, coordinator::CemRlOptionsFromConfig(config.cemrl()),
                                                          out_dir, this);
  }

  Status Run();

  // coordinator::DriverPorts
  coordinator::StepCounts Counts() const override { return {steps_.counted_steps(), steps_.total_env_steps()}; }
  const nn::MlpShape& ActorShape() const override { return td3_->actor_shape(); }
  bool TrainingDone() const override { return steps_.counted_steps() >= budget_; }
  Status BetweenEpisodes(const coordinator::Driver& driver) override;
  Status RlPhase() override;
  Status AwaitRlProgress() override { return Status::OK(); }
  Status RlActor(DriverActor* actor) override;
  Status Fitness(uint64_t generation, const std::vector<float>& params, double* fitness) override;
  Status MakeChildren(uint64_t generation, const std::vector<float>& parent, double f_before,
                      std::vector<coordinator::DriverChild>* children) override;
  Status ClusterStates(uint64_t generation, std::vector<float>* states) override;
  Status RunElites(uint64_t generation, const std::vector<DriverActor>& elites, const std::vector<uint64_t>& streams,
                   std::vector<coordinator::EliteEpisode>* episodes) override;
  Status RunStoredEpisodes(uint64_t generation, const std::vector<DriverActor>& actors,
                           const std::vector<uint64_t>& streams,
                           std::vector<coordinator::EliteEpisode>* episodes) override;
  Status TrainActors(uint64_t generation, int critic_steps, int actor_steps, const std::vector<uint64_t>& streams,
                     std::vector<DriverActor>* actors) override;
  Status SetRlActor(const std::vector<float>& params) override;
  void BestArchiveChanged(const DriverActor&) override {}  // the next curve row reads driver().best_archive()
  Status GenerationDone(const io::GenerationRecord& record, double seconds) override;
  Status EndTraining() override;
  Status MeasureOutput(const DriverActor* best_elite, coordinator::OutputMeasurement* out) override;
  coordinator::RunTotals Totals() const override {
    return {Seconds(), trainer_->td3().updates(), trainer_->update_seconds()};
  }

 private:
  Status Setup();
  // The driver of this run's algorithm.
  coordinator::Driver& driver() {
    if (erl_) return *erl_;
    if (cemrl_) return *cemrl_;
    return driver_;
  }
  const coordinator::Driver& driver() const { return const_cast<ReferenceRun*>(this)->driver(); }
  // The elites' (LCERL, ERL) or the samples' (CEM-RL) episodes, noise-free unless LCERL's noise is set, stored and
  // counted; trained on (one update per step) when train.
  Status RunEpisodes(const std::vector<DriverActor>& actors, const std::vector<uint64_t>& streams, bool train,
                     std::vector<coordinator::EliteEpisode>* episodes);
  std::string Label() const {
    return config::Algorithm_Name(config_.algorithm()) + " " + spec_.name + " seed " + std::to_string(config_.seed());
  }
  // The run's whole state at the top of Algorithm 1's loop; the newest two files kept.
  Status SaveCheckpoint();
  // The newest checkpoint that reads and fits; sets *curve_bytes / *generations_bytes to where the files end.
  Status RestoreNewestCheckpoint(uint64_t* curve_bytes, uint64_t* generations_bytes);
  Status Restore(const ReferenceState& state, const io::CheckpointContents& contents);
  // Called after every counted-or-not step batch: curve rows at each multiple of eval.interval_steps reached.
  void MaybeEvaluate();
  void WriteCurveRow(int64_t counted_label);
  void MaybeProgress(const char* phase);
  // One stored, counted (RL or elite) step; returns whether the budget allows another.
  // OK, or the trainer's divergence with the run and j.
  Status TrainingHealth() const;
  bool OnTrainingStep(const rollout_worker::StepRecord& step, EpisodeKind kind, bool train = true);
  double FitnessOf(const std::vector<float>& params, uint64_t generation);
  learner::EvalResult Evaluate(const float* actor_params, int episodes);
  double Seconds() const {
    return resumed_seconds_ + std::chrono::duration<double>(Clock::now() - start_).count();
  }

  const config::RunConfig& config_;
  const config::LcerlConfig& lcerl_;
  std::string out_dir_;
  bool resume_;
  const std::atomic<bool>* stop_;
  int64_t budget_;
  coordinator::StepAccounting steps_;
  coordinator::LcerlDriver driver_;
  std::unique_ptr<coordinator::ErlDriver> erl_;  // algorithm ERL: its driver, instead of driver_
  std::unique_ptr<coordinator::CemRlDriver> cemrl_;  // algorithm CEMRL: its driver, instead of driver_

  std::unique_ptr<env::Env> rl_env_, rollout_env_, eval_env_;
  env::TaskSpec spec_;
  std::unique_ptr<learner::RlTrainer> trainer_;
  learner::Td3* td3_ = nullptr;  // trainer_'s
  std::optional<io::RecordFile> curve_, generations_;  // curve.csv, generations.jsonl
  Status write_error_;  // the first curve row that could not be written
  std::unique_ptr<io::MetricsWriter> metrics_;  // curve rows again, for TensorBoard
  int64_t next_eval_ = 0;
  int64_t last_row_ = -1;
  double last_rl_eval_ = std::nan("");
  double last_best_eval_ = std::nan("");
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

  const int64_t interval = config_.checkpoint().interval_steps();
  next_checkpoint_ = interval > 0 ? interval : -1;

  std::error_code ec;
  std::filesystem::create_directories(out_dir_, ec);
  if (ec) return Status::IOError(out_dir_ + ": cannot create directory: " + ec.message());
  const std::string curve_path = out_dir_ + "/curve.csv", generations_path = out_dir_ + "/generations.jsonl";
  uint64_t curve_bytes = 0, generations_bytes = 0;
  if (resume_)
    if (Status s = RestoreNewestCheckpoint(&curve_bytes, &generations_bytes); !s.ok()) return s;
  // Resumed: rows and generations after the checkpoint are written again.
  auto curve = resume_ ? io::RecordFile::Reopen(curve_path, curve_bytes)
                       : io::RecordFile::Create(curve_path, io::CurveHeader());
  if (!curve.ok()) return curve.status();
  auto generations = resume_ ? io::RecordFile::Reopen(generations_path, generations_bytes)
                             : io::RecordFile::Create(generations_path, "");
  if (!generations.ok()) return generations.status();
  curve_.emplace(std::move(*curve));
  generations_.emplace(std::move(*generations));
  kill_at_ = TestHookStep("LCERL_TEST_REFERENCE_KILL_AT_STEP");
  if (resume_)
    if (Status s = io::CutMetricsAfterStep(out_dir_, "reference", steps_.counted_steps()); !s.ok()) return s;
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
  if (erl_) erl_->SaveTo(state.mutable_erl_driver());
  else if (cemrl_) cemrl_->SaveTo(state.mutable_cemrl_driver());
  else driver_.SaveTo(state.mutable_driver());
  state.set_next_eval_step(next_eval_);
  state.set_last_row_step(last_row_);
  state.set_last_rl_eval(last_rl_eval_);
  state.set_last_best_eval(last_best_eval_);
  state.set_wall_seconds(Seconds());
  // On disk before the checkpoint that records their lengths.
  auto curve_bytes = curve_->Sync();
  if (!curve_bytes.ok()) return curve_bytes.status();
  auto generations_bytes = generations_->Sync();
  if (!generations_bytes.ok()) return generations_bytes.status();
  state.set_curve_bytes(*curve_bytes);
  state.set_generations_bytes(*generations_bytes);
  state.set_next_checkpoint_step(next_checkpoint_);
  return io::SaveCheckpoint({out_dir_ + "/checkpoints", kRole, ++checkpoint_sequence_, steps_.counted_steps(),
                             config::DefiningConfigText(config_)},
                            state, blobs, /*keep=*/2);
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
  if (erl_ ? !state.has_erl_driver() : cemrl_ ? !state.has_cemrl_driver() : !state.has_driver())
    return Status::Corruption(erl_     ? "no ERL state in a checkpoint of an ERL run"
                              : cemrl_ ? "no CEM-RL state in a checkpoint of a CEMRL run"
                                       : "no Algorithm 1 state (a checkpoint of an lcerl before the one driver): "
                                         "start the run afresh");
  if (Status s = trainer_->RestoreFrom(state.trainer(), contents); !s.ok()) return s;
  const size_t actor_size = td3_->actor().size();
  if (Status s = erl_     ? erl_->RestoreFrom(state.erl_driver(), actor_size)
                 : cemrl_ ? cemrl_->RestoreFrom(state.cemrl_driver(), actor_size)
                          : driver_.RestoreFrom(state.driver(), actor_size);
      !s.ok())
    return s;
  steps_.Restore(state.counted_steps(), state.total_env_steps());
  next_eval_ = state.next_eval_step();
  last_row_ = state.last_row_step();
  last_rl_eval_ = state.last_rl_eval();
  last_best_eval_ = state.last_best_eval();
  resumed_seconds_ = state.wall_seconds();
  next_checkpoint_ = state.next_checkpoint_step();
  return Status::OK();
}

learner::EvalResult ReferenceRun::Evaluate(const float* actor_params, int episodes) {
  const uint64_t eval_seed = config_.seed() + static_cast<uint64_t>(config_.eval().seed_offset());
  if (actor_params == nullptr) {  // the RL actor, through TD3's own forward pass
    const learner::Policy rl = [this](const float* obs, float* action) { td3_->Act(obs, action); };
    return learner::EvaluatePolicy(*eval_env_, rl, eval_seed, episodes);
  }
  rollout_worker::ActorPolicy actor(td3_->actor_shape(), actor_params, spec_);
  const learner::Policy policy = [&actor](const float* obs, float* action) { actor(obs, action); };
  return learner::EvaluatePolicy(*eval_env_, policy, eval_seed, episodes);
}

void ReferenceRun::WriteCurveRow(int64_t counted_label) {
  const int episodes = config_.eval().episodes();
  const learner::EvalResult rl_eval = Evaluate(nullptr, episodes);
  last_rl_eval_ = rl_eval.return_mean;
  io::CurveRow row;
  row.counted_steps = counted_label;
  row.total_env_steps = steps_.total_env_steps();
  row.wall_seconds = Seconds();
  row.rl_return_mean = rl_eval.return_mean;
  row.rl_return_std = rl_eval.return_std;
  const DriverActor& best_archive = driver().best_archive();
  if (best_archive.id >= 0) {
    const learner::EvalResult best_eval = Evaluate(best_archive.params.data(), episodes);
    last_best_eval_ = best_eval.return_mean;
    row.has_best_archive = true;
    row.best_archive_return_mean = best_eval.return_mean;
    row.best_archive_return_std = best_eval.return_std;
  }
  // Rows are written from inside episodes: the first failure stops the run at the next episode's end.
  if (Status s = curve_->Append(io::CurveLine(row)); !s.ok() && write_error_.ok()) write_error_ = s;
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
  spdlog::info("{}: {} counted {}/{} ({:.1f}%), total env steps {}, {:.0f} counted steps/s, "
               "generation {}, last eval rl {:.1f} {} {:.1f}, ETA {}",
               Label(), phase, counted, budget_, 100.0 * counted / budget_, steps_.total_env_steps(), rate,
               driver().generation(), last_rl_eval_, erl_ || cemrl_ ? "champion" : "best-archive", last_best_eval_,
               FormatDuration((budget_ - counted) / std::max(rate, 1e-9)));
  last_progress_ = now;
  progress_counted_ = counted;
}

bool ReferenceRun::OnTrainingStep(const rollout_worker::StepRecord& step, EpisodeKind kind, bool train) {
  steps_.Record(kind, 1);
  if (steps_.counted_steps() == kill_at_) std::raise(SIGKILL);  // a crash mid-episode, for the resume tests
  // Algorithm 1 lines 7 and 31: one update per stored transition, after the random warm-up.
  if (train) {
    trainer_->Train(step.obs, step.action, step.reward, step.next_obs, step.terminated, kind == EpisodeKind::kRl,
                    steps_.counted_steps());
  } else {
    trainer_->Store(step.obs, step.action, step.reward, step.next_obs, step.terminated, kind == EpisodeKind::kRl);
  }
  MaybeEvaluate();
  MaybeProgress(kind == EpisodeKind::kRl ? (steps_.counted_steps() < trainer_->start_steps() ? "warm-up" : "rl")
                                         : erl_ || cemrl_ ? "population" : "elites");
  return steps_.counted_steps() < budget_ && trainer_->health().ok();
}

Status ReferenceRun::TrainingHealth() const {
  return trainer_->health().WithContext(Label() + ", counted step " + std::to_string(steps_.counted_steps()));
}

Status ReferenceRun::BetweenEpisodes(const coordinator::Driver&) {
  if (!write_error_.ok()) return write_error_;
  const int64_t j = steps_.counted_steps();
  const bool stopping = stop_ != nullptr && stop_->load();
  if (!stopping && (next_checkpoint_ <= 0 || j < next_checkpoint_)) return Status::OK();
  if (!stopping || j >= next_checkpoint_) {
    const int64_t interval = config_.checkpoint().interval_steps();
    if (interval > 0) next_checkpoint_ = (j / interval + 1) * interval;
  }
  const Status saved = SaveCheckpoint();
  if (saved.ok()) spdlog::info("checkpoint {} at counted step {}", checkpoint_sequence_, j);
  else spdlog::error("checkpoint {} not taken: {}", checkpoint_sequence_, saved.ToString());
  if (!stopping) return Status::OK();
  (void)curve_->Close();  // a write that failed was reported by Append or Sync already
  (void)generations_->Close();
  if (!saved.ok()) return Status::Cancelled("stopped at counted step " + std::to_string(j) + " without a checkpoint");
  return Status::Cancelled("stopped at counted step " + std::to_string(j) + "; checkpoint " +
                           std::to_string(checkpoint_sequence_) + " continues it (lcerl train --resume)");
}

Status ReferenceRun::RlPhase() {
  const rollout_worker::ActionFn act = [this](const float* obs, float* action) {
    trainer_->RlAction(steps_.counted_steps(), obs, action);
  };
  rollout_worker::RunEpisode(*rl_env_, trainer_->rl_reset_rng(), act, [this](const rollout_worker::StepRecord& step) {
    return OnTrainingStep(step, EpisodeKind::kRl);
  });
  return TrainingHealth();
}

Status ReferenceRun::RlActor(DriverActor* actor) {
  *actor = {-1, 0, td3_->actor()};
  return Status::OK();
}

// Every fitness evaluation of generation g starts from the same initial states (stream "fitness-reset", g), so
// f_before and the candidates are compared on common random numbers [R].
double ReferenceRun::FitnessOf(const std::vector<float>& params, uint64_t generation) {
  int64_t env_steps = 0;
  const double f = rollout_worker::GenerationFitness(*rollout_env_, td3_->actor_shape(), params.data(),
                                                     config_.seed(), generation, lcerl_.fitness_episodes(),
                                                     &env_steps);
  steps_.Record(EpisodeKind::kFitness, env_steps);
  MaybeEvaluate();
  return f;
}

Status ReferenceRun::Fitness(uint64_t generation, const std::vector<float>& params, double* fitness) {
  *fitness = FitnessOf(params, generation);
  return Status::OK();
}

Status ReferenceRun::MakeChildren(uint64_t generation, const std::vector<float>& parent, double f_before,
                                  std::vector<coordinator::DriverChild>* children) {
  const uint64_t seed = config_.seed();
  const nn::MlpShape& actor_shape = td3_->actor_shape();
  const rollout_worker::MutationOptions mutation = rollout_worker::MutationOptionsFromConfig(lcerl_);
  const learner::SgdMutationOptions sgd = learner::SgdMutationOptionsFromConfig(lcerl_);
  for (coordinator::DriverChild& child : *children) {
    const uint64_t child_id = static_cast<uint64_t>(child.record.id);
    if (child.record.op != "sgd") {
      Rng state_rng = Rng::Stream(seed, streams::kSensitivityStates, child_id);
      const std::vector<float> states = learner::SampleStates(trainer_->personal(), lcerl_.sensitivity_states(),
                                                              /*with_replacement=*/false, state_rng);
      rollout_worker::MutationResult result = rollout_worker::MutateChild(
          actor_shape, parent, states, f_before, mutation, seed, child_id,
          [this, generation](const std::vector<float>& params) { return FitnessOf(params, generation); });
      child.record.mutated = true;
      child.record.winner = rollout_worker::MutationWinnerName(result.winner);
      for (const rollout_worker::MutationRound& r : result.rounds)
        child.record.rounds.push_back({r.sigma, r.alpha, r.f_plus, r.f_minus});
      child.record.fitness = result.fitness;
      child.params = std::move(result.params);
    } else {
      child.params = parent;
      Rng sgd_rng = Rng::Stream(seed, streams::kSgdMutation, child_id);
      learner::SgdMutate(actor_shape, td3_->critic_shape(), td3_->critic(0), trainer_->replay(), sgd, sgd_rng,
                         &child.params, &td3_->lanes());
      child.record.fitness = FitnessOf(child.params, generation);
    }
    MaybeProgress("mutation");
  }
  return Status::OK();
}

Status ReferenceRun::ClusterStates(uint64_t generation, std::vector<float>* states) {
  Rng state_rng = Rng::Stream(config_.seed(), streams::kClusterStates, generation);
  *states = learner::SampleStates(trainer_->replay(), lcerl_.cluster_states(), /*with_replacement=*/false, state_rng);
  return Status::OK();
}

Status ReferenceRun::RunElites(uint64_t, const std::vector<DriverActor>& elites,
                               const std::vector<uint64_t>& streams, std::vector<coordinator::EliteEpisode>* episodes) {
  return RunEpisodes(elites, streams, /*train=*/true, episodes);
}

Status ReferenceRun::RunStoredEpisodes(uint64_t, const std::vector<DriverActor>& actors,
                                       const std::vector<uint64_t>& streams,
                                       std::vector<coordinator::EliteEpisode>* episodes) {
  return RunEpisodes(actors, streams, /*train=*/false, episodes);
}

Status ReferenceRun::RunEpisodes(const std::vector<DriverActor>& actors, const std::vector<uint64_t>& streams,
                                 bool train, std::vector<coordinator::EliteEpisode>* episodes) {
  for (size_t e = 0; e < actors.size() && steps_.counted_steps() < budget_; ++e) {
    rollout_worker::ElitePolicy policy(td3_->actor_shape(), actors[e].params.data(), spec_,
                                       config::EliteExplorationNoise(config_), config_.seed(), streams[e]);
    const rollout_worker::EpisodeResult episode = rollout_worker::RunEpisode(
        *rollout_env_, policy.reset_rng(), [&policy](const float* obs, float* action) { policy(obs, action); },
        [this, train](const rollout_worker::StepRecord& step) {
          return OnTrainingStep(step, EpisodeKind::kElite, train);
        });
    episodes->push_back({episode.episode_return, episode.steps, !episode.stopped});
    if (Status s = TrainingHealth(); !s.ok()) return s;
  }
  return Status::OK();
}

Status ReferenceRun::TrainActors(uint64_t, int critic_steps, int actor_steps,
                                 const std::vector<uint64_t>& actor_streams, std::vector<DriverActor>* actors) {
  // [R] the critics' batches and the actors' steps use the td3.* fields, as every arm's learner does.
  learner::CemRlGradientOptions options;
  options.critic_steps = critic_steps;
  options.actor = {.steps = actor_steps, .batch = config_.td3().batch_size(), .lr = config_.td3().actor_lr()};
  for (size_t i = 0; i < actors->size(); ++i) {
    Rng rng = Rng::Stream(config_.seed(), streams::kCemRlActor, actor_streams[i]);
    trainer_->TrainIndividual(options, rng, &(*actors)[i].params);
    if (Status s = TrainingHealth(); !s.ok()) return s;
  }
  return Status::OK();
}

Status ReferenceRun::SetRlActor(const std::vector<float>& params) {
  if (params.size() != td3_->actor().size())
    return Status::Internal("an RL actor of " + std::to_string(params.size()) + " parameters for a network of " +
                            std::to_string(td3_->actor().size()));
  td3_->mutable_actor() = params;
  return Status::OK();
}

Status ReferenceRun::GenerationDone(const io::GenerationRecord& record, double) {
  return generations_->Append(io::GenerationJson(record));
}

Status ReferenceRun::EndTraining() {
  if (last_row_ != budget_) WriteCurveRow(budget_);
  if (!write_error_.ok()) return write_error_;
  if (Status s = curve_->Close(); !s.ok()) return s;
  return generations_->Close();
}

Status ReferenceRun::MeasureOutput(const DriverActor* best_elite, coordinator::OutputMeasurement* out) {
  const int episodes = lcerl_.final_eval_episodes();
  out->rl_params = td3_->actor();
  const learner::EvalResult rl = Evaluate(nullptr, episodes);
  out->rl = {rl.return_mean, rl.return_std};
  if (best_elite != nullptr) {
    const learner::EvalResult elite = Evaluate(best_elite->params.data(), episodes);
    out->best_elite = {elite.return_mean, elite.return_std};
  }
  return Status::OK();
}

Status ReferenceRun::Run() {
  if (Status s = Setup(); !s.ok()) return s;
  start_ = last_progress_ = Clock::now();
  progress_counted_ = steps_.counted_steps();
  const std::string resumed = resume_ ? ", resumed at j = " + std::to_string(steps_.counted_steps()) : "";
  if (cemrl_) {
    const config::CemRlConfig& cem = config_.cemrl();
    spdlog::info("CEM-RL reference run: {} seed {}, budget {} counted steps ({}), population {}, {} trained by TD3 "
                 "steps from j > {}{}",
                 spec_.name, config_.seed(), budget_, config::StepCounting_Name(steps_.mode()), cem.population_size(),
                 cem.trained_individuals(), cem.gradient_start_steps(), resumed);
  } else if (erl_) {
    const config::ErlConfig& erl = config_.erl();
    spdlog::info("ERL reference run: {} seed {}, budget {} counted steps ({}), population {} x {} episodes, "
                 "{} learner, RL actor synced every {} generations{}",
                 spec_.name, config_.seed(), budget_, config::StepCounting_Name(steps_.mode()),
                 erl.population_size(), erl.episodes_per_actor(), config::Algorithm_Name(erl.learner()),
                 erl.sync_period(), resumed);
  } else {
    const coordinator::LateStartGate& gate = driver_.gate();
    spdlog::info("LCERL reference run: {} seed {}, budget {} counted steps ({}), EA from j = {}{}{}", spec_.name,
                 config_.seed(), budget_, config::StepCounting_Name(steps_.mode()), gate.late_start_step(),
                 gate.early_stop_step() >= 0 ? " until j = " + std::to_string(gate.early_stop_step()) : "", resumed);
  }
  if (!resume_) MaybeEvaluate();  // the row at j = 0
  return driver().Run();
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
  if (!config::IsPopulationAlgorithm(config.algorithm())) {
    // TD3/DDPG/SAC: no EA, so the embedded trainer is Algorithm 1 without lines 10-35 (SAC: with its learner).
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
