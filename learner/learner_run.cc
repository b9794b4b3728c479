#include "learner/learner_run.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <string>

#include "common/dds/vocabulary.h"
#include "common/env/registry.h"
#include "common/episode/episode_runner.h"
#include "common/episode/evaluation.h"
#include "common/episode/task_options.h"
#include "common/util/test_hooks.h"
#include "common/util/text.h"
#include "learner/cpu_affinity.h"
#include "learner/sgd_mutation.h"
#include "learner/state_sampling.h"

namespace lcerl::learner {
namespace {

// Adds the lifetime of this object to *total.
class ScopedSeconds {
 public:
  explicit ScopedSeconds(double* total) : total_(total) {}
  ~ScopedSeconds() { *total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  double* total_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// service.side_thread, with AUTO resolved against the number of CPUs this process may run on.
bool UseSideThread(const config::RunConfig& config, size_t usable_cpus) {
  switch (config.service().side_thread()) {
    case config::SIDE_THREAD_ON:
      return true;
    case config::SIDE_THREAD_OFF:
      return false;
    default:
      return usable_cpus > static_cast<size_t>(std::max(1, config.td3().threads()));
  }
}

}  // namespace

StatusOr<std::unique_ptr<LearnerRun>> LearnerRun::Create(const config::RunConfig& config, Hooks hooks) {
  std::unique_ptr<LearnerRun> run(new LearnerRun(config, std::move(hooks)));
  run->budget_ = config.budget().counted_steps();
  run->kill_at_step_ = TestHookStep("LCERL_TEST_LEARNER_KILL_AT_STEP");
  run->async_ = config.service().mode() == config::ASYNC;
  if (run->async_ && config.budget().counting() == config::EVERY_STEP)
    return Status::InvalidArgument("budget.counting EVERY_STEP needs service.mode LOCKSTEP (async mode counts "
                                   "PAPER_LITERAL only)");
  run->update_to_data_ = config.service().update_to_data_ratio();  // in (0, 1000]: the config check's
  const env::TaskOptions options = episode::TaskOptionsFromConfig(config.task());
  for (auto* e : {&run->rl_env_, &run->eval_env_}) {
    auto made = env::MakeEnv(config.task().name(), options);
    if (!made.ok()) return made.status();
    *e = std::move(*made);
  }
  auto trainer = RlTrainer::Create(config, run->rl_env_->spec());
  if (!trainer.ok()) return trainer.status();
  run->trainer_ = std::move(*trainer);
  run->actor_shape_ = run->trainer_->td3().actor_shape();
  run->critic_shape_ = run->trainer_->td3().critic_shape();
  return run;
}

LearnerRun::~LearnerRun() { StopSideThread(); }

void LearnerRun::PlaceThreads(const std::vector<int>& allowed_cpus) {
  std::vector<int> update_cpus = trainer_->td3().lanes().lane_cpus();  // 2 lanes: pinned by the executor
  if (update_cpus.empty()) {
    // One lane: this thread keeps the CPU it runs on (unpinned beside the workers, updates cost 36 % more).
    update_cpus = CpusFromCurrent(1);
    if (!PinThread(pthread_self(), update_cpus)) update_cpus.clear();
  }
  if (!async_ || !UseSideThread(config_, allowed_cpus.size())) return;
  // At most one generation's SGD children and an evaluation or two wait; a fuller queue holds the updates back.
  side_ = std::make_unique<SideThread>(static_cast<size_t>(config_.lcerl().population_size()) + 4);
  std::vector<int> others;
  for (int cpu : allowed_cpus) {
    if (std::find(update_cpus.begin(), update_cpus.end(), cpu) == update_cpus.end()) others.push_back(cpu);
  }
  // Set either way: created by this (pinned) thread, the side thread would otherwise share its CPU. With none to
  // spare (side_thread ON) it may run anywhere the process may.
  side_->PinTo(others.empty() ? allowed_cpus : others);
  std::string where = others.empty() ? "anywhere (no CPU beside the updates')" : "on CPU";
  for (int cpu : others) where += " " + std::to_string(cpu);
  spdlog::info("SGD children and learning-curve evaluations run on a side thread (service.side_thread), {}", where);
}

void LearnerRun::StopSideThread() { side_.reset(); }

void LearnerRun::AddRow(const EvalRow& row, msg::LearnerReport* report) {
  report->eval_steps().push_back(static_cast<uint64_t>(row.label));
  report->eval_counted_steps().push_back(static_cast<uint64_t>(row.counted));
  report->eval_return_mean().push_back(row.mean);
  report->eval_return_std().push_back(row.std);
}

void LearnerRun::Measure(int64_t label, msg::LearnerReport* report) {
  last_row_ = label;
  // The actor as it is at j = label; the evaluation reads only this copy and eval_env_ (no one else's).
  auto evaluate = [this, label, counted = counted_, actor = trainer_->td3().actor()] {
    const ScopedSeconds timed(&eval_seconds_);
    episode::ActorPolicy policy(actor_shape_, actor.data(), eval_env_->spec());
    const uint64_t eval_seed = config_.seed() + static_cast<uint64_t>(config_.eval().seed_offset());
    const episode::EvalResult eval = episode::EvaluatePolicy(
        *eval_env_, [&policy](const float* obs, float* action) { policy(obs, action); }, eval_seed,
        config_.eval().episodes());
    return EvalRow{label, counted, eval.return_mean, eval.return_std};
  };
  if (!side_) return AddRow(evaluate(), report);
  side_->Post([this, evaluate = std::move(evaluate)] {
    if (hooks_.stopping()) return;  // the run is over: nobody waits for this row
    const EvalRow row = evaluate();
    std::lock_guard<std::mutex> lock(side_mu_);
    side_evals_.push_back(row);
  });
}

void LearnerRun::TakeSideEvals(msg::LearnerReport* report) {
  if (!side_) return;  // called after every async step: no lock without a side thread
  std::lock_guard<std::mutex> lock(side_mu_);
  for (const EvalRow& row : side_evals_) AddRow(row, report);
  side_evals_.clear();
}

void LearnerRun::MaybeEvaluate(msg::LearnerReport* report) {
  while (counted_ >= next_eval_ && next_eval_ <= budget_) {
    Measure(next_eval_, report);
    next_eval_ += config_.eval().interval_steps();
  }
}

bool LearnerRun::OnStep(const float* obs, const float* action, float reward, const float* next_obs,
                        bool terminated, bool rl) {
  ++counted_;
  if (!first_update_ && counted_ >= trainer_->start_steps()) first_update_ = Clock::now();
  if (counted_ == kill_at_step_) {
    spdlog::warn("test hook: killing this learner at j = {}", counted_);
    std::raise(SIGKILL);
  }
  if (!async_) {
    trainer_->Train(obs, action, reward, next_obs, terminated, rl, counted_);
    return counted_ < budget_ && trainer_->health().ok();  // a divergence ends the episode; the service reports it
  }
  trainer_->Store(obs, action, reward, next_obs, terminated, rl);
  if (counted_ >= trainer_->start_steps()) {
    update_credit_ += update_to_data_;
    for (; update_credit_ >= 1; update_credit_ -= 1) trainer_->Update();
  }
  return counted_ < budget_ && trainer_->health().ok();
}

void LearnerRun::RlEpisode(msg::LearnerReport* report) {
  if (counted_ >= budget_) return;
  episode::RunEpisode(
      *rl_env_, trainer_->rl_reset_rng(),
      [this](const float* obs, float* action) { trainer_->RlAction(counted_, obs, action); },
      [&](const episode::StepRecord& s) {
        const bool more = OnStep(s.obs, s.action, s.reward, s.next_obs, s.terminated, /*rl=*/true);
        MaybeEvaluate(report);
        if ((counted_ & 255) == 0) hooks_.heartbeat();
        return more;
      });
}

bool LearnerRun::ApplyElites(const std::vector<uint64_t>& tasks, const EliteSource& source,
                             msg::LearnerReport* report) {
  EliteInbox::Step step;
  for (uint64_t task : tasks) {
    if (counted_ >= budget_ || !trainer_->health().ok()) break;
    int64_t applied = 0;
    for (bool more = true; more; ++applied) {
      const Fetch fetched = source(task, applied, &step);
      if (fetched == Fetch::kStopped) return false;
      if (fetched == Fetch::kEnded) break;
      more = OnStep(step.obs.data(), step.action.data(), step.reward, step.next_obs.data(), step.terminated,
                    /*rl=*/false);
      MaybeEvaluate(report);
      if ((counted_ & 255) == 0) hooks_.heartbeat();
    }
    report->elite_steps().push_back(static_cast<uint64_t>(applied));
  }
  return true;
}

void LearnerRun::CountFitness(const std::vector<uint64_t>& steps_per_evaluation, msg::LearnerReport* report) {
  // The fitness episodes a generation ran count one evaluation at a time, as in the reference runner; the RL
  // actor does not change meanwhile, so a row measured here is the one measured there.
  for (uint64_t steps : steps_per_evaluation) {
    counted_ += static_cast<int64_t>(steps);
    MaybeEvaluate(report);
  }
}

void LearnerRun::Finish(msg::LearnerReport* report) {
  if (last_row_ != budget_) Measure(budget_, report);
  if (side_) side_->Drain();  // the curve's last points
}

void LearnerRun::RunAsync(msg::LearnerReport* report,
                          const std::function<void(msg::LearnerReport*)>& between_steps,
                          const std::function<void(msg::LearnerReport*)>& after_episode,
                          const std::function<bool()>& yield) {
  while (counted_ < budget_ && !hooks_.stopping() && trainer_->health().ok()) {
    episode::RunEpisode(
        *rl_env_, trainer_->rl_reset_rng(),
        [this](const float* obs, float* action) { trainer_->RlAction(counted_, obs, action); },
        [&](const episode::StepRecord& s) {
          OnStep(s.obs, s.action, s.reward, s.next_obs, s.terminated, /*rl=*/true);
          MaybeEvaluate(report);
          between_steps(report);
          if ((counted_ & 255) == 0) hooks_.heartbeat();
          return counted_ < budget_ && !hooks_.stopping() && trainer_->health().ok();
        });
    after_episode(report);
    if (yield()) break;
  }
  if (side_) side_->Drain();
  TakeSideEvals(report);
}

void LearnerRun::ApplyArrived(const EliteInbox::Step& step, msg::LearnerReport* report) {
  OnStep(step.obs.data(), step.action.data(), step.reward, step.next_obs.data(), step.terminated, /*rl=*/false);
  MaybeEvaluate(report);
}

void LearnerRun::MakeSgdChild(const msg::SgdChildRequest& r, std::function<void(dds::WireActor)> publish) {
  Td3& td3 = trainer_->td3();
  SgdMutationOptions options = SgdMutationOptionsFromConfig(config_.lcerl());
  if (r.steps() > 0) options.steps = static_cast<int>(r.steps());
  dds::WireActor child{r.child_actor_id(), 0, std::string(dds::origin::kSgd), -1, actor_shape_, td3.actor()};
  if (trainer_->replay().size() == 0) return publish(std::move(child));
  Rng rng = Rng::Stream(config_.seed(), "sgd-mutation", r.seed());
  if (!side_) {
    const ScopedSeconds timed(&sgd_seconds_);
    SgdMutate(actor_shape_, critic_shape_, td3.critic(0), trainer_->replay(), options, rng, &child.params, &td3.lanes());
    return publish(std::move(child));
  }
  // The child of D, the critic and the actor as they are now (the same bits as the inline mutation at this
  // moment); the updates go on meanwhile.
  side_->Post([this, child = std::move(child), critic = td3.critic(0), options, publish = std::move(publish),
               states = SampleSgdStates(trainer_->replay(), options, rng)]() mutable {
    if (hooks_.stopping()) return;  // the run is over: nobody waits for this child
    {
      const ScopedSeconds timed(&sgd_seconds_);
      SgdMutateOnStates(actor_shape_, critic_shape_, critic, states, options, &child.params);
    }
    publish(std::move(child));
  });
}

std::vector<float> LearnerRun::SampleStates(const msg::StateSampleRequest& r) const {
  Rng rng = Rng::Stream(config_.seed(), r.stream(), r.seed());
  const bool with_replacement = !r.without_replacement();
  return r.source() == dds::state_source::kPersonal
             ? learner::SampleStates(trainer_->personal(), r.count(), with_replacement, rng)
             : learner::SampleStates(trainer_->replay(), r.count(), with_replacement, rng);
}

double LearnerRun::update_phase_seconds() const {
  return first_update_ ? std::chrono::duration<double>(Clock::now() - *first_update_).count() : 0.0;
}

void LearnerRun::SaveTo(LearnerServiceState* state, std::vector<io::CheckpointBlob>* blobs) const {
  trainer_->SaveTo(state->mutable_trainer(), blobs);
  state->set_counted_steps(counted_);
  state->set_next_eval_step(next_eval_);
  state->set_last_row_step(last_row_);
  state->set_next_actor_version(next_version_);
  state->set_published_actor_version(published_version_);
  state->set_update_credit(update_credit_);
}

Status LearnerRun::RestoreFrom(const LearnerServiceState& state, const io::CheckpointContents& contents) {
  // A checkpoint's CRC says its bytes are the ones written, not that its counts make sense for this run.
  const int64_t j = state.counted_steps();
  if (j < 0 || j > budget_)
    return Status::Corruption("j = " + std::to_string(j) + " is outside [0, " + std::to_string(budget_) + "]");
  if (state.last_row_step() > j || state.next_eval_step() < 0)
    return Status::Corruption("learning-curve row at " + std::to_string(state.last_row_step()) + ", next at " +
                              std::to_string(state.next_eval_step()) + ", at j = " + std::to_string(j));
  if (!std::isfinite(state.update_credit()) || state.update_credit() < 0 || state.update_credit() > 1000)
    return Status::Corruption("update credit " + NumberText(state.update_credit()) + " is outside [0, 1000]");
  if (Status s = trainer_->RestoreFrom(state.trainer(), contents); !s.ok()) return s;
  counted_ = state.counted_steps();
  next_eval_ = state.next_eval_step();
  last_row_ = state.last_row_step();
  published_version_ = state.published_actor_version();
  next_version_ = state.published_actor_version();  // the next publication re-publishes this version
  update_credit_ = state.update_credit();
  return Status::OK();
}

}  // namespace lcerl::learner
