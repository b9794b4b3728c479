#include "deploy/cli/launcher.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

#include "common/config/config.h"
#include "common/dds/typed_topic.h"
#include "common/dds/vocabulary.h"
#include "common/io/checkpoint_file.h"
#include "common/util/log.h"

extern char** environ;

namespace lcerl::launcher {
namespace {

using Clock = std::chrono::steady_clock;
std::atomic<int> g_interrupts{0};  // SIGINT/SIGTERM received

struct Child {
  std::string name;  // "coordinator", "learner", "worker-0", ...
  pid_t pid = -1;
  int out_fd = -1;   // the child's stdout and stderr
  std::string partial_line;
  bool exited = false;
  int exit_code = 0;  // 128 + signal if killed
  bool essential = true;
  bool stopped_by_us = false;  // still running when StopAll signalled it
  std::FILE* log = nullptr;  // <out_dir>/logs/<name>.log
};

std::string BinDir(const std::string& configured) {
  if (!configured.empty()) return configured;
  std::error_code ec;
  return std::filesystem::read_symlink("/proc/self/exe", ec).parent_path().string();
}

Status Spawn(Child& child, const std::string& binary, const std::vector<std::string>& args) {
  if (access(binary.c_str(), X_OK) != 0) return Status::NotFound(binary + ": not found or not executable");
  int fds[2];
  if (pipe(fds) != 0) return Status::IOError("pipe failed");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  std::vector<std::string> argv_storage = {binary};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Its own process group: a terminal's Ctrl-C reaches only the launcher, which decides how the children stop
  // (a checkpoint first).
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  const int rc = posix_spawn(&child.pid, binary.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    return Status::IOError(binary + ": spawn failed");
  }
  child.out_fd = fds[0];
  fcntl(child.out_fd, F_SETFL, O_NONBLOCK);
  return Status::OK();
}

// Forwards complete lines of every child to our stderr, prefixed with the child's name.
void PumpOutput(std::vector<Child>& children, int timeout_ms) {
  std::vector<pollfd> polls;
  for (Child& c : children)
    if (c.out_fd >= 0) polls.push_back({c.out_fd, POLLIN, 0});
  if (polls.empty() || poll(polls.data(), polls.size(), timeout_ms) <= 0) return;
  char buffer[16384];
  for (Child& c : children) {
    if (c.out_fd < 0) continue;
    for (;;) {
      const ssize_t n = read(c.out_fd, buffer, sizeof(buffer));
      if (n == 0) {  // EOF: the child closed its output
        close(c.out_fd);
        c.out_fd = -1;
        break;
      }
      if (n < 0) break;  // EAGAIN: nothing more now
      c.partial_line.append(buffer, static_cast<size_t>(n));
      size_t start = 0;
      for (size_t nl; (nl = c.partial_line.find('\n', start)) != std::string::npos; start = nl + 1) {
        const int length = static_cast<int>(nl - start);
        std::fprintf(stderr, "%-12s| %.*s\n", c.name.c_str(), length, c.partial_line.data() + start);
        if (c.log != nullptr) std::fprintf(c.log, "%.*s\n", length, c.partial_line.data() + start);
      }
      if (c.log != nullptr) std::fflush(c.log);
      c.partial_line.erase(0, start);
    }
  }
}

void ReapExited(std::vector<Child>& children) {
  for (Child& c : children) {
    if (c.exited) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) != c.pid) continue;
    c.exited = true;
    c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
}

// SIGTERM to every child still running (each stops like on run control STOP), SIGKILL after the grace period.
void StopAll(std::vector<Child>& children, std::chrono::seconds grace) {
  for (Child& c : children) {
    if (c.exited) continue;
    c.stopped_by_us = true;
    kill(c.pid, SIGTERM);
  }
  const auto deadline = Clock::now() + grace;
  while (Clock::now() < deadline) {
    PumpOutput(children, 50);
    ReapExited(children);
    bool all = true;
    for (const Child& c : children) all = all && c.exited;
    if (all) return;
  }
  for (Child& c : children)
    if (!c.exited) kill(c.pid, SIGKILL);
  for (Child& c : children) {
    if (c.exited) continue;
    int status = 0;
    waitpid(c.pid, &status, 0);
    c.exited = true;
    c.exit_code = 128 + SIGKILL;
  }
}

// What the status topics last said, for the combined progress line: of this launch's own learner and
// coordinator only (process ids <host>-<pid>), never of a process that writes status under the run's id.
struct RunView {
  std::mutex mu;
  std::set<std::string> own_process_ids;
  msg::CoordinatorStatus coordinator;
  msg::LearnerStatus learner;
  bool have_coordinator = false, have_learner = false;
};

std::string Duration(double seconds) {
  const long s = static_cast<long>(seconds);
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%ldh%02ldm%02lds", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

void PrintProgress(RunView& view, Clock::time_point start, int64_t* last_counted, Clock::time_point* last_time) {
  std::lock_guard<std::mutex> lock(view.mu);
  if (!view.have_coordinator) {
    spdlog::info("progress: waiting for the coordinator's status");
    return;
  }
  const auto now = Clock::now();
  const auto& c = view.coordinator;
  // The learner counts every stored step as it happens; the coordinator only once per generation.
  const int64_t counted = static_cast<int64_t>(
      view.have_learner ? std::max(view.learner.env_steps(), c.counted_steps()) : c.counted_steps());
  const double dt = std::chrono::duration<double>(now - *last_time).count();
  const double rate = dt > 0 ? (counted - *last_counted) / dt : 0;
  const double elapsed = std::chrono::duration<double>(now - start).count();
  const double overall = elapsed > 0 ? counted / elapsed : 0;
  const double eta = overall > 0 ? (static_cast<double>(c.budget_steps()) - counted) / overall : 0;
  spdlog::info("counted {}/{} ({:.1f}%), {:.0f} steps/s, {:.0f} updates/s, phase {}, generation {}, last eval {:.1f}, "
               "workers {}, ETA {}",
               counted, c.budget_steps(), c.budget_steps() ? 100.0 * counted / c.budget_steps() : 0.0, rate,
               view.have_learner ? view.learner.updates_per_second() : 0.0, c.phase(), c.generation(),
               c.last_eval_return(), c.workers_alive(), Duration(eta));
  *last_counted = counted;
  *last_time = now;
}

}  // namespace

Outcome Launch(const LaunchOptions& options, std::string* failure) {
  g_interrupts = 0;
  struct sigaction on_signal {};
  on_signal.sa_handler = [](int) { ++g_interrupts; };
  sigaction(SIGINT, &on_signal, nullptr);
  sigaction(SIGTERM, &on_signal, nullptr);

  const config::RunConfig& config = options.config;
  // A run id of this launch: concurrent launches of one config on one domain never hear each other.
  const std::string run_id = config::EffectiveRunId(config) + "-" + std::to_string(getpid());
  const int domain = options.domain >= 0 ? options.domain : config.dds().domain();
  std::vector<std::string> common = options.config_args;
  for (const std::string& set : {"run_id=" + run_id, "output_dir=" + options.out_dir,
                                 "service.workers=" + std::to_string(config.service().workers())})
    common.insert(common.end(), {"--set", set});
  common.insert(common.end(), {"--domain", std::to_string(domain), "--log-level", options.log_level});
  if (!options.discovery_server.empty()) common.insert(common.end(), {"--discovery-server", options.discovery_server});
  if (!options.security_dir.empty()) common.insert(common.end(), {"--security", options.security_dir});

  // Our own view of the run: the status topics, read with this run's id.
  dds::ParticipantOptions participant_options = dds::OptionsFromConfig(config.dds(), "launcher", domain,
                                                                       options.discovery_server, options.security_dir);
  auto participant = dds::Participant::Create(participant_options);
  if (!participant.ok()) return *failure = participant.status().message(), Outcome::kFailed;
  RunView view;
  auto coordinator_status = dds::TopicReader<msg::CoordinatorStatus>::Create(
      **participant, dds::TopicId::kCoordinatorStatus, run_id, [&view](const msg::CoordinatorStatus& m) {
        std::lock_guard<std::mutex> lock(view.mu);
        if (view.own_process_ids.count(m.process_id()) == 0) return;
        view.coordinator = m;
        view.have_coordinator = true;
      });
  auto learner_status = dds::TopicReader<msg::LearnerStatus>::Create(
      **participant, dds::TopicId::kLearnerStatus, run_id, [&view](const msg::LearnerStatus& m) {
        std::lock_guard<std::mutex> lock(view.mu);
        if (view.own_process_ids.count(m.process_id()) == 0) return;
        view.learner = m;
        view.have_learner = true;
      });
  if (!coordinator_status.ok() || !learner_status.ok())
    return *failure = "could not subscribe to the status topics", Outcome::kFailed;

  const std::string bin_dir = BinDir(options.bin_dir);
  std::vector<Child> children;
  children.push_back({"learner", -1, -1, "", false, 0, true});
  children.push_back({"coordinator", -1, -1, "", false, 0, true});
  for (int i = 0; i < config.service().workers(); ++i)
    children.push_back({"worker-" + std::to_string(i), -1, -1, "", false, 0, false});
  const std::string log_dir = options.out_dir + "/logs";
  std::error_code log_ec;
  std::filesystem::create_directories(log_dir, log_ec);
  for (Child& c : children) {
    c.log = std::fopen((log_dir + "/" + c.name + ".log").c_str(), "a");
    if (c.log == nullptr) spdlog::warn("{}/{}.log: cannot open; that child's log goes to the terminal only", log_dir, c.name);
  }
  struct CloseLogs {
    std::vector<Child>& children;
    ~CloseLogs() {
      for (Child& c : children)
        if (c.log != nullptr) std::fclose(c.log), c.log = nullptr;
    }
  } close_logs{children};
  for (Child& c : children) {
    const std::string binary = bin_dir + "/lcerl-" + (c.essential ? c.name : std::string("worker"));
    std::vector<std::string> args = common;
    if (c.name == "coordinator" && options.resume) args.push_back("--resume");
    if (Status s = Spawn(c, binary, args); !s.ok()) {
      c.exited = true;
      c.exit_code = 127;
      StopAll(children, std::chrono::seconds(5));
      return *failure = c.name + ": " + s.message(), Outcome::kFailed;
    }
    if (c.essential) {
      std::lock_guard<std::mutex> lock(view.mu);
      view.own_process_ids.insert(DefaultProcessId(c.pid));
    }
  }
  spdlog::info("run {} on domain {}: learner, coordinator and {} worker(s); output in {}", run_id, domain,
               config.service().workers(), options.out_dir);

  const auto start = Clock::now();
  auto next_progress = start + std::chrono::seconds(2);
  auto last_time = start;
  int64_t last_counted = 0;
  std::vector<std::string> failed;
  const std::string checkpoint_dir = options.out_dir + "/checkpoints";
  auto control = dds::TopicWriter<msg::RunControl>::Create(**participant, dds::TopicId::kControl);
  bool checkpoint_asked = false;
  uint64_t checkpoint_before = 0;
  Clock::time_point checkpoint_deadline;
  for (;;) {
    PumpOutput(children, 100);
    ReapExited(children);
    if (g_interrupts > 0) {
      // A checkpoint first (the coordinator takes it after the current RL episode or generation), so that
      // `lcerl train --resume` loses nothing; a second signal, or a minute without it, stops at once.
      if (!checkpoint_asked && g_interrupts == 1 && control.ok()) {
        checkpoint_asked = true;
        checkpoint_deadline = Clock::now() + std::chrono::seconds(60);
        const std::vector<uint64_t> seen = io::ListCheckpoints(checkpoint_dir, "coordinator");
        checkpoint_before = seen.empty() ? 0 : seen.back();
        msg::RunControl request;
        request.run_id(run_id);
        request.command_id(1);
        request.command(std::string(dds::control::kCheckpoint));
        request.issuer("launcher " + std::to_string(getpid()));
        if (Status s = (*control)->Write(request); s.ok())
          spdlog::warn("interrupted: taking a checkpoint before stopping (again to stop at once)");
        else
          spdlog::error("interrupted: the checkpoint request was not sent ({}); again to stop at once", s.ToString());
      }
      const std::vector<uint64_t> seen = checkpoint_asked ? io::ListCheckpoints(checkpoint_dir, "coordinator")
                                                          : std::vector<uint64_t>{};
      const bool checkpointed = !seen.empty() && seen.back() > checkpoint_before;
      if (!checkpoint_asked || checkpointed || g_interrupts > 1 || Clock::now() > checkpoint_deadline) {
        if (checkpointed) spdlog::warn("checkpoint {} written: resume with lcerl train --resume {}", seen.back(), options.out_dir);
        spdlog::warn("interrupted: stopping every child");
        StopAll(children, std::chrono::seconds(10));
        return *failure = "interrupted", Outcome::kInterrupted;
      }
    }
    bool coordinator_done = false, essential_failed = false;
    int workers_left = 0;
    for (Child& c : children) {
      if (c.exited && c.exit_code != 0 && std::find(failed.begin(), failed.end(), c.name) == failed.end()) {
        failed.push_back(c.name);
        spdlog::error("{} (pid {}) failed with exit code {}", c.name, c.pid, c.exit_code);
        essential_failed = essential_failed || c.essential;
      }
      if (c.name == "coordinator" && c.exited && c.exit_code == 0) coordinator_done = true;
      // A worker that exited 0 heard STOP: the run is ending, not short of workers.
      if (!c.essential && (!c.exited || c.exit_code == 0)) ++workers_left;
    }
    if (essential_failed || (!coordinator_done && workers_left == 0)) {
      if (workers_left == 0 && !essential_failed) spdlog::error("no worker left");
      StopAll(children, std::chrono::seconds(10));
      std::string names;
      for (const Child& c : children)
        if (c.exited && c.exit_code != 0 && c.exit_code != 128 + SIGTERM)
          names += (names.empty() ? "" : ", ") + c.name + " (exit " + std::to_string(c.exit_code) + ")";
      return *failure = "failed: " + (names.empty() ? std::string("no worker left") : names), Outcome::kFailed;
    }
    if (coordinator_done) break;
    if (Clock::now() >= next_progress && options.progress_seconds > 0) {
      PrintProgress(view, start, &last_counted, &last_time);
      next_progress = Clock::now() + std::chrono::milliseconds(static_cast<int64_t>(options.progress_seconds * 1000));
    }
  }
  // The coordinator published STOP when it finished: the others end on their own.
  const auto deadline = Clock::now() + std::chrono::seconds(15);
  for (bool all = false; !all && Clock::now() < deadline;) {
    PumpOutput(children, 50);
    ReapExited(children);
    all = true;
    for (const Child& c : children) all = all && c.exited;
  }
  StopAll(children, std::chrono::seconds(5));
  PumpOutput(children, 0);
  std::string names;
  for (const Child& c : children) {
    if (c.exit_code == 0) continue;
    // A worker that did not end on the coordinator's STOP (frozen, or stuck) and was stopped here after the run
    // completed has lost nothing: the run's results are whole. Said, but not a failure.
    if (!c.essential && c.stopped_by_us) {
      spdlog::warn("{} did not end after the run completed and was stopped (exit {})", c.name, c.exit_code);
      continue;
    }
    names += (names.empty() ? "" : ", ") + c.name + " (exit " + std::to_string(c.exit_code) + ")";
  }
  if (!names.empty()) return *failure = "the run completed but " + names + " failed", Outcome::kFailed;
  return Outcome::kCompleted;
}

}  // namespace lcerl::launcher
