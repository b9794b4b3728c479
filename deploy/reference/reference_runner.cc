#include "deploy/reference/reference_runner.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/config/config.h"
#include "common/env/registry.h"
#include "common/io/eval_scalars.h"
#include "common/io/metrics_writer.h"
#include "common/nn/actor_file.h"
#include "common/rng/rng.h"
#include "coordinator/archive.h"
#include "coordinator/generation_selection.h"
#include "coordinator/late_start_gate.h"
#include "coordinator/output_choice.h"
#include "coordinator/run_records.h"
#include "coordinator/step_accounting.h"
#include "learner/embedded_trainer.h"
#include "learner/evaluation.h"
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

std::string FormatDuration(double seconds) {
  const int64_t s = static_cast<int64_t>(std::max(0.0, seconds));
  char text[32];
  std::snprintf(text, sizeof(text), "%lldh%02lldm%02llds", static_cast<long long>(s / 3600),
                static_cast<long long>(s / 60 % 60), static_cast<long long>(s % 60));
  return text;
}

Status WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) return Status::IOError(path + ": cannot write");
  return Status::OK();
}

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

class ReferenceRun {
 public:
  ReferenceRun(const config::RunConfig& config, const std::string& out_dir)
      : config_(config),
        lcerl_(config.lcerl()),
        out_dir_(out_dir),
        budget_(config.budget().counted_steps()),
        gate_(coordinator::LateStartGate::FromConfig(config)),
        steps_(config.budget().counting()) {}

  Status Run();

 private:
  Status Setup();
  void RlEpisode();
  void Generation();
  // Called after every counted-or-not step batch: curve rows at each multiple of eval.interval_steps reached.
  void MaybeEvaluate();
  void WriteCurveRow(int64_t counted_label);
  void MaybeProgress(const char* phase);
  // One stored, counted (RL or elite) step; returns whether the budget allows another.
  bool OnTrainingStep(const rollout_worker::StepRecord& step, EpisodeKind kind);
  double Fitness(const std::vector<float>& params, uint64_t generation);
  double Seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  const config::RunConfig& config_;
  const config::LcerlConfig& lcerl_;
  std::string out_dir_;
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

  std::error_code ec;
  std::filesystem::create_directories(out_dir_, ec);
  if (ec) return Status::IOError(out_dir_ + ": cannot create directory: " + ec.message());
  curve_ = std::fopen((out_dir_ + "/curve.csv").c_str(), "w");
  generations_ = std::fopen((out_dir_ + "/generations.jsonl").c_str(), "w");
  if (curve_ == nullptr || generations_ == nullptr) return Status::IOError(out_dir_ + ": cannot open output files");
  std::fputs(coordinator::CurveHeader().c_str(), curve_);
  auto metrics = io::MetricsWriter::Open(out_dir_, "reference");
  if (!metrics.ok()) return metrics.status();
  metrics_ = std::move(*metrics);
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
  if (Status s = metrics_->Write(counted_label, io::EvalScalars(point)); !s.ok()) spdlog::warn("{}", s.ToString());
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
  for (size_t e = 0; e < last_elites_.size() && steps_.counted_steps() < budget_; ++e) {
    rollout_worker::ActorPolicy policy(actor_shape, last_elites_[e].params.data(), spec_);
    Rng reset_rng = Rng::Stream(seed, "elite-reset", g * static_cast<uint64_t>(n) + e);
    const rollout_worker::EpisodeResult episode = rollout_worker::RunEpisode(
        *rollout_env_, reset_rng, [&policy](const float* obs, float* action) { policy(obs, action); },
        [this](const rollout_worker::StepRecord& step) { return OnTrainingStep(step, EpisodeKind::kElite); });
    elite_returns.push_back(episode.episode_return);
    elite_steps.push_back(episode.steps);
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
    coordinator::ChildRecord child{c.id, c.op};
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
  spdlog::info("LCERL reference run: {} seed {}, budget {} counted steps ({}), EA from j = {}{}", spec_.name,
               config_.seed(), budget_, config::StepCounting_Name(steps_.mode()), gate_.late_start_step(),
               gate_.early_stop_step() >= 0 ? " until j = " + std::to_string(gate_.early_stop_step()) : "");
  MaybeEvaluate();  // the row at j = 0
  while (steps_.counted_steps() < budget_) {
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
  if (Status s = WriteText(out_dir_ + "/output.json", summary); !s.ok()) return s;
  spdlog::info("LCERL {} seed {}: done in {}, {} generations, {} counted / {} total env steps, output {} "
               "(rl {:.1f}, best elite {:.1f})",
               spec_.name, config_.seed(), FormatDuration(Seconds()), generation_, steps_.counted_steps(),
               steps_.total_env_steps(), coordinator::OutputActorName(choice), rl_eval.return_mean,
               elite_eval.return_mean);
  return Status::OK();
}

}  // namespace

Status RunReference(const config::RunConfig& config, const std::string& out_dir, bool resume) {
  if (resume && config.algorithm() == config::LCERL)
    return Status::InvalidArgument("the reference runner takes no checkpoints: LCERL runs resume under the service");
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return Status::IOError(out_dir + ": cannot create directory: " + ec.message());
  if (Status s = WriteText(out_dir + "/config.pbtxt", config::EffectiveConfigText(config)); !s.ok()) return s;
  if (config.algorithm() != config::LCERL) {
    // TD3/DDPG: no EA, so the embedded trainer is Algorithm 1 without lines 10-35.
    if (Status s = WriteText(out_dir + "/generations.jsonl", ""); !s.ok()) return s;
    learner::TrainerOptions options = learner::TrainerOptionsFromConfig(config);
    options.resume = resume;
    return learner::TrainEmbedded(options, out_dir);
  }
  ReferenceRun run(config, out_dir);
  return run.Run();
}

}  // namespace lcerl::reference
