#include "learner/embedded_trainer.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "common/config/config.h"
#include "common/io/checkpoint_file.h"
#include "common/io/eval_scalars.h"
#include "common/io/metrics_writer.h"
#include "common/io/record_file.h"
#include "common/io/run_records.h"
#include "common/episode/episode_runner.h"
#include "common/nn/actor_file.h"
#include "common/util/test_hooks.h"
#include "common/util/text.h"
#include "learner/learner_state.pb.h"
#include "learner/rl_trainer.h"

namespace lcerl::learner {
namespace {

using Clock = std::chrono::steady_clock;

Status ValidateOptions(const TrainerOptions& o) {
  if (o.total_steps <= 0) return Status::InvalidArgument("total_steps must be positive");
  if (o.start_steps < 0) return Status::InvalidArgument("start_steps must not be negative");
  if (o.eval_interval <= 0) return Status::InvalidArgument("eval_interval must be positive");
  if (o.eval_episodes <= 0) return Status::InvalidArgument("eval_episodes must be positive");
  if (o.replay_capacity <= 0) return Status::InvalidArgument("replay_capacity must be positive");
  if (o.exploration_noise < 0) return Status::InvalidArgument("exploration_noise must not be negative");
  if (o.td3.batch_size <= 0) return Status::InvalidArgument("td3.batch_size must be positive");
  if (o.td3.policy_delay <= 0) return Status::InvalidArgument("td3.policy_delay must be positive");
  if (o.td3.threads < 1 || o.td3.threads > 2) return Status::InvalidArgument("threads must be 1 or 2");
  if (o.algorithm == Algorithm::kSac && o.sac.batch_size <= 0)
    return Status::InvalidArgument("sac batch_size must be positive");
  if (o.algorithm == Algorithm::kSac && (o.sac.threads < 1 || o.sac.threads > 2))
    return Status::InvalidArgument("threads must be 1 or 2");
  if (o.algorithm == Algorithm::kSac && !(o.sac.initial_alpha > 0 && o.sac.alpha_lr > 0))
    return Status::InvalidArgument("sac initial_alpha and alpha_lr must be positive");
  if (o.algorithm == Algorithm::kSac && !(o.sac.log_std_min < o.sac.log_std_max))
    return Status::InvalidArgument("sac log_std_min must be below log_std_max");
  return Status::OK();
}

StatusOr<std::unique_ptr<env::Env>> MakeTaskEnv(const TrainerOptions& o) {
  if (o.env_factory) return o.env_factory();
  return env::MakeEnv(o.task, o.task_options);
}

// What a checkpoint restores besides the trainer (TD3, D, the streams).
struct Progress {
  int64_t counted = 0, episodes = 0, next_checkpoint = -1;
  double last_episode_return = std::nan(""), wall_seconds = 0;
  EvalResult last_eval;
  uint64_t curve_bytes = 0;
};

constexpr char kRole[] = "trainer";

Status SaveCheckpoint(const std::string& dir, uint64_t sequence, const std::string& config_text,
                      const RlTrainer& trainer, const Progress& p) {
  EmbeddedTrainerState state;
  std::vector<io::CheckpointBlob> blobs;
  trainer.SaveTo(state.mutable_trainer(), &blobs);
  state.set_counted_steps(p.counted);
  state.set_episodes(p.episodes);
  state.set_last_episode_return(p.last_episode_return);
  state.set_last_eval_mean(p.last_eval.return_mean);
  state.set_last_eval_std(p.last_eval.return_std);
  state.set_wall_seconds(p.wall_seconds);
  state.set_curve_bytes(p.curve_bytes);
  state.set_next_checkpoint_step(p.next_checkpoint);
  return io::SaveCheckpoint({dir, kRole, sequence, p.counted, config_text}, state, blobs, /*keep=*/2);
}

// The newest checkpoint in dir that reads and fits; *sequence is its number.
Status LoadNewestCheckpoint(const std::string& dir, const std::string& config_text, RlTrainer* trainer,
                            Progress* p, uint64_t* sequence) {
  const std::vector<uint64_t> sequences = io::ListCheckpoints(dir, kRole);
  for (auto it = sequences.rbegin(); it != sequences.rend(); ++it) {
    const std::string path = io::CheckpointPath(dir, kRole, *it);
    EmbeddedTrainerState state;
    auto contents = io::ReadCheckpointState(path, kRole, *it, config_text, &state,
                                            config::NormalizeDefiningConfigText);
    Status s = contents.status();
    if (s.ok() && !state.has_trainer()) {
      s = Status::Corruption(path + ": no trainer state (written by a version before the trainer ran on RlTrainer; "
                             "such checkpoints cannot be resumed: start the run again)");
    }
    if (s.ok()) s = trainer->RestoreFrom(state.trainer(), *contents).WithContext(path);
    if (!s.ok()) {
      spdlog::error("{}; trying the previous checkpoint", s.ToString());
      continue;
    }
    p->counted = state.counted_steps();
    p->episodes = state.episodes();
    p->last_episode_return = state.last_episode_return();
    p->last_eval.return_mean = state.last_eval_mean();
    p->last_eval.return_std = state.last_eval_std();
    p->wall_seconds = state.wall_seconds();
    p->curve_bytes = state.curve_bytes();
    p->next_checkpoint = state.next_checkpoint_step();
    *sequence = *it;
    return Status::OK();
  }
  return Status::NotFound(dir + ": no trainer checkpoint that reads");
}

}  // namespace

Status TrainEmbedded(const TrainerOptions& options, const std::string& out_dir, TrainerResult* result) {
  if (Status valid = ValidateOptions(options); !valid.ok()) return valid;
  auto train_env_or = MakeTaskEnv(options);
  if (!train_env_or.ok()) return train_env_or.status();
  auto eval_env_or = MakeTaskEnv(options);
  if (!eval_env_or.ok()) return eval_env_or.status();
  env::Env& train_env = **train_env_or;
  env::Env& eval_env = **eval_env_or;
  const env::TaskSpec& spec = train_env.spec();
  auto trainer_or = RlTrainer::Create(options, spec, /*personal_buffer_capacity=*/0);
  if (!trainer_or.ok()) return trainer_or.status();
  RlTrainer& trainer = **trainer_or;

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return Status::IOError(out_dir + ": cannot create directory: " + ec.message());
  const Policy greedy = [&trainer](const float* obs, float* action) { trainer.GreedyAction(obs, action); };
  const uint64_t eval_seed = options.seed + options.eval_seed_offset;
  const std::string checkpoint_dir = out_dir + "/checkpoints";
  Progress progress;
  progress.next_checkpoint = options.checkpoint_interval > 0 ? options.checkpoint_interval : -1;
  uint64_t checkpoint_sequence = 0;
  if (options.resume) {
    if (Status s = LoadNewestCheckpoint(checkpoint_dir, options.config_text, &trainer, &progress,
                                        &checkpoint_sequence);
        !s.ok())
      return s;
    spdlog::info("resumed from checkpoint {} at step {}", checkpoint_sequence, progress.counted);
  }
  const int64_t kill_at = TestHookStep("LCERL_TEST_TRAINER_KILL_AT_STEP");  // a crash mid-run

  // Resumed: rows after the checkpoint are written again.
  const std::string curve_path = out_dir + "/curve.csv";
  auto curve = options.resume ? io::RecordFile::Reopen(curve_path, progress.curve_bytes)
                              : io::RecordFile::Create(curve_path, io::CurveHeader());
  if (!curve.ok()) return curve.status();
  if (options.resume)
    if (Status s = io::CutMetricsAfterStep(out_dir, "trainer", progress.counted); !s.ok()) return s;
  auto metrics = io::MetricsWriter::Open(out_dir, "trainer");  // curve rows again, for TensorBoard
  if (!metrics.ok()) return metrics.status();

  const Clock::time_point start =
      Clock::now() - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(progress.wall_seconds));
  auto seconds_since_start = [&start] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  EvalResult last_eval = progress.last_eval;
  int64_t updates_here = 0;
  Status write_error;  // the first curve row that could not be written: the run stops there
  auto evaluate = [&](int64_t counted) {
    last_eval = EvaluatePolicy(eval_env, greedy, eval_seed, options.eval_episodes);
    // Evaluation episodes are neither counted nor stored (spec): total env steps = counted steps here.
    io::CurveRow row;
    row.counted_steps = row.total_env_steps = counted;
    row.wall_seconds = seconds_since_start();
    row.rl_return_mean = last_eval.return_mean;
    row.rl_return_std = last_eval.return_std;
    if (Status s = curve->Append(io::CurveLine(row)); !s.ok() && write_error.ok()) write_error = s;
    io::EvalPoint point;
    point.rl_return_mean = last_eval.return_mean;
    point.rl_return_std = last_eval.return_std;
    point.total_env_steps = counted;
    point.wall_seconds = seconds_since_start();
    // Metrics are for watching; a full disk shows in curve.csv's own writes, so a failure here only warns.
    std::vector<io::Scalar> scalars = io::EvalScalars(point);
    // Only once this process has updated (a resumed run's first row would show the figures' zero start).
    if (updates_here > 0)
      io::AppendLearnerScalars(trainer.updates(), trainer.last_critic_loss(), trainer.last_mean_q(), &scalars);
    if (Status s = (*metrics)->Write(counted, scalars); !s.ok()) spdlog::warn("{}", s.ToString());
  };

  const char* algorithm = options.algorithm == Algorithm::kTd3    ? "TD3"
                          : options.algorithm == Algorithm::kDdpg ? "DDPG"
                                                                  : "SAC";
  int64_t counted = progress.counted, episodes = progress.episodes;
  double last_episode_return = progress.last_episode_return;
  Clock::time_point last_progress = Clock::now();
  int64_t progress_steps = counted;
  auto maybe_report_progress = [&] {
    if (options.progress_seconds <= 0) return;
    const Clock::time_point now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_progress).count();
    if (since < options.progress_seconds) return;
    const double rate = (counted - progress_steps) / since;
    spdlog::info("{} {} seed {}: step {}/{} ({:.1f}%), {:.0f} steps/s, ETA {}, episodes {}, last return {:.1f}, "
                 "last eval {:.1f} +- {:.1f}",
                 algorithm, spec.name, options.seed, counted, options.total_steps,
                 100.0 * counted / options.total_steps, rate,
                 FormatDuration((options.total_steps - counted) / std::max(rate, 1e-9)), episodes, last_episode_return,
                 last_eval.return_mean, last_eval.return_std);
    last_progress = now;
    progress_steps = counted;
  };

  // A resumed run's checkpoint followed its step's evaluation, so only a fresh run evaluates here.
  if (!options.resume) evaluate(0);
  // The sfujim/TD3 protocol is Algorithm 1's RL actor alone: its action rule, and every step stored and trained on.
  const episode::ActionFn act = [&](const float* obs, float* action) { trainer.RlAction(counted, obs, action); };
  const episode::StepFn on_step = [&](const episode::StepRecord& step) {
    ++counted;
    trainer.Train(step.obs, step.action, step.reward, step.next_obs, step.terminated, /*rl_step=*/false, counted);
    if (counted >= trainer.start_steps()) ++updates_here;
    if (counted == kill_at) std::raise(SIGKILL);
    if (counted % options.eval_interval == 0 || counted == options.total_steps) evaluate(counted);
    maybe_report_progress();
    // The budget may end an episode early; so may a write error or a divergence.
    return counted < options.total_steps && write_error.ok() && trainer.health().ok();
  };
  while (counted < options.total_steps) {
    const episode::EpisodeResult episode = episode::RunEpisode(train_env, trainer.rl_reset_rng(), act, on_step);
    if (!write_error.ok()) return write_error;
    if (!trainer.health().ok()) {
      (void)curve->Close();  // the rows so far are the run's record up to the divergence
      return trainer.health().WithContext(std::string(algorithm) + " " + spec.name + " seed " +
                                          std::to_string(options.seed) + ", step " + std::to_string(counted));
    }
    if (episode.stopped) break;
    last_episode_return = episode.episode_return;
    ++episodes;
    // A checkpoint is taken where an episode ended, before the next reset.
    const bool stopping = options.stop != nullptr && options.stop->load() && counted < options.total_steps;
    const bool periodic =
        progress.next_checkpoint > 0 && counted >= progress.next_checkpoint && counted < options.total_steps;
    if (!stopping && !periodic) continue;
    if (periodic) progress.next_checkpoint = (counted / options.checkpoint_interval + 1) * options.checkpoint_interval;
    progress.counted = counted;
    progress.episodes = episodes;
    progress.last_episode_return = last_episode_return;
    progress.last_eval = last_eval;
    progress.wall_seconds = seconds_since_start();
    auto curve_bytes = curve->Sync();
    progress.curve_bytes = curve_bytes.ok() ? *curve_bytes : 0;
    const Status s = !curve_bytes.ok() ? curve_bytes.status()
                                       : SaveCheckpoint(checkpoint_dir, ++checkpoint_sequence, options.config_text,
                                                        trainer, progress);
    if (s.ok()) spdlog::info("checkpoint {} at step {}", checkpoint_sequence, counted);
    else spdlog::error("checkpoint {} not taken: {}", checkpoint_sequence, s.ToString());
    if (stopping) {
      (void)curve->Close();  // a write that failed was reported by Append or Sync already
      if (!s.ok()) return Status::Cancelled("stopped at step " + std::to_string(counted) + " without a checkpoint");
      return Status::Cancelled("stopped at step " + std::to_string(counted) + "; checkpoint " +
                               std::to_string(checkpoint_sequence) + " continues it (lcerl train --resume)");
    }
  }
  if (Status closed = curve->Close(); !closed.ok()) return closed;

  nn::MlpShape actor_shape;
  std::vector<float> actor;
  trainer.FinalActor(&actor_shape, &actor);
  if (Status saved = nn::SaveActor(out_dir + "/final_actor.pb", actor_shape, actor.data()); !saved.ok()) return saved;
  const double wall = seconds_since_start();
  spdlog::info("{} {} seed {}: done, {} steps in {}, final eval {:.1f} +- {:.1f}", algorithm, spec.name, options.seed, options.total_steps,
               FormatDuration(wall), last_eval.return_mean, last_eval.return_std);
  if (result != nullptr) {
    result->final_eval = last_eval;
    result->wall_seconds = wall;
    result->counted_steps = options.total_steps;
    result->final_actor = std::move(actor);
    result->actor_shape = actor_shape;
  }
  return Status::OK();
}

}  // namespace lcerl::learner
