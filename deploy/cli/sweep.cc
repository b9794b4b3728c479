#include "deploy/cli/sweep.h"

#include <fcntl.h>
#include <sched.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/util/text.h"
#include "common/config/config.h"
#include "common/io/checkpoint_file.h"
#include "common/io/run_records.h"
#include "common/util/args.h"
#include "common/util/log.h"
#include "deploy/cli/report.h"
#include "deploy/cli/sweep_plan.pb.h"

namespace lcerl {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr const char* kProgram = "lcerl sweep";
constexpr uint32_t kPlanFormatVersion = 1;

std::atomic<int> g_signals{0};
extern "C" void OnSweepSignal(int) { g_signals.fetch_add(1); }

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.push_back("");
  return parts;
}

// "0-4", "3", "0,2,7-9": ascending order of first mention, no repeats.
StatusOr<std::vector<uint64_t>> ParseSeeds(const std::string& spec) {
  std::vector<uint64_t> seeds;
  if (spec.empty()) return Status::InvalidArgument("--seeds: empty (expected e.g. 0-4 or 0,1,2)");
  for (const std::string& part : Split(spec, ',')) {
    const size_t dash = part.find('-');
    char* end = nullptr;
    const std::string first_text = part.substr(0, dash), last_text = dash == std::string::npos ? part : part.substr(dash + 1);
    if (first_text.empty() || last_text.empty() || first_text[0] == '-' || last_text[0] == '-')
      return Status::InvalidArgument("--seeds " + spec + ": '" + part + "' is not a seed or a range A-B");
    const unsigned long long first = std::strtoull(first_text.c_str(), &end, 10);
    if (*end != '\0') return Status::InvalidArgument("--seeds " + spec + ": '" + first_text + "' is not a number");
    const unsigned long long last = std::strtoull(last_text.c_str(), &end, 10);
    if (*end != '\0') return Status::InvalidArgument("--seeds " + spec + ": '" + last_text + "' is not a number");
    if (last < first) return Status::InvalidArgument("--seeds " + spec + ": the range " + part + " is empty");
    if (last - first > 100000) return Status::InvalidArgument("--seeds " + spec + ": the range " + part + " is too long");
    for (unsigned long long s = first; s <= last; ++s)
      if (std::find(seeds.begin(), seeds.end(), s) == seeds.end()) seeds.push_back(s);
  }
  return seeds;
}

bool ValidArmChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '=' || c == '+';
}

bool ValidArmName(const std::string& name) {
  if (name.empty() || name == "." || name == ".." || name == "logs" || name == "report") return false;
  return std::all_of(name.begin(), name.end(), ValidArmChar);
}

// One arm as given on the command line, before the grid.
struct ArmSpec {
  std::string name, file;
  std::vector<std::string> sets;
};

// NAME:FILE[:a.b=V;c.d=W]; FILE empty = --config.
StatusOr<ArmSpec> ParseArm(const std::string& spec, const std::string& default_file) {
  const size_t colon = spec.find(':');
  ArmSpec arm;
  arm.name = spec.substr(0, colon);
  if (colon != std::string::npos) {
    const std::string rest = spec.substr(colon + 1);
    const size_t second = rest.find(':');
    arm.file = rest.substr(0, second);
    if (second != std::string::npos)
      for (const std::string& set : Split(rest.substr(second + 1), ';'))
        if (!set.empty()) arm.sets.push_back(set);
  }
  if (arm.file.empty()) arm.file = default_file;
  if (!ValidArmName(arm.name))
    return Status::InvalidArgument("--arm " + spec + ": the name '" + arm.name +
                                   "' must be letters, digits and _-.=+ (it names a directory)");
  if (arm.file.empty())
    return Status::InvalidArgument("--arm " + spec + ": no config file (NAME:FILE[:a.b=V;...], or --config)");
  return arm;
}

struct GridAxis {
  std::string field;  // a.b.c
  std::vector<std::string> values;
};

StatusOr<GridAxis> ParseGrid(const std::string& spec) {
  const size_t eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    return Status::InvalidArgument("--grid " + spec + ": expected a.b=V1,V2,...");
  GridAxis axis{spec.substr(0, eq), Split(spec.substr(eq + 1), ',')};
  if (axis.values.empty() || std::find(axis.values.begin(), axis.values.end(), "") != axis.values.end())
    return Status::InvalidArgument("--grid " + spec + ": an empty value");
  return axis;
}

// The arms of the plan: each --arm (or the --config alone) times every grid cell, validated.
StatusOr<sweep::SweepPlan> MakePlan(const std::string& base_file, const std::vector<std::string>& base_sets,
                                    const std::vector<std::string>& arm_specs,
                                    const std::vector<std::string>& grid_specs) {
  std::vector<ArmSpec> arms;
  for (const std::string& spec : arm_specs) {
    auto arm = ParseArm(spec, base_file);
    if (!arm.ok()) return arm.status();
    arms.push_back(std::move(*arm));
  }
  if (arms.empty()) {
    if (base_file.empty()) return Status::InvalidArgument("give --config FILE or at least one --arm NAME:FILE");
    arms.push_back({fs::path(base_file).stem().string(), base_file, {}});
    if (!ValidArmName(arms.back().name)) arms.back().name = "base";
  }
  std::vector<GridAxis> grid;
  for (const std::string& spec : grid_specs) {
    auto axis = ParseGrid(spec);
    if (!axis.ok()) return axis.status();
    for (const std::string& value : axis->values) {  // the field and each value's type, named as given
      config::RunConfig probe;
      if (Status s = config::ApplyOverride(axis->field + "=" + value, &probe); !s.ok())
        return Status::InvalidArgument("--grid " + spec + ": " + s.message());
    }
    grid.push_back(std::move(*axis));
  }
  size_t cells = 1;
  for (const GridAxis& axis : grid) cells *= axis.values.size();
  if (cells > 10000) return Status::InvalidArgument("--grid: " + std::to_string(cells) + " cells is too many");

  sweep::SweepPlan plan;
  plan.set_format_version(kPlanFormatVersion);
  for (const ArmSpec& arm : arms) {
    for (size_t cell = 0; cell < cells; ++cell) {
      // One run per CPU: one learner thread, unless a --set says otherwise.
      std::vector<std::string> sets = {"td3.threads=1"};
      sets.insert(sets.end(), base_sets.begin(), base_sets.end());
      sets.insert(sets.end(), arm.sets.begin(), arm.sets.end());
      std::string name = arm.name;
      size_t rest = cell;
      for (const GridAxis& axis : grid) {
        const std::string& value = axis.values[rest % axis.values.size()];
        rest /= axis.values.size();
        sets.push_back(axis.field + "=" + value);
        const size_t dot = axis.field.rfind('.');
        name += "_" + axis.field.substr(dot == std::string::npos ? 0 : dot + 1) + "=" + value;
      }
      for (char& c : name)
        if (!ValidArmChar(c)) c = '_';
      auto config = config::LoadRunConfig(arm.file, sets);
      if (!config.ok()) return config.status().WithContext("arm " + name);
      for (const sweep::SweepArm& other : plan.arm())
        if (other.name() == name) return Status::InvalidArgument("two arms are named " + name);
      sweep::SweepArm* out = plan.add_arm();
      out->set_name(name);
      out->set_config_text(config::EffectiveConfigText(*config));
    }
  }
  return plan;
}

std::string PlanText(const sweep::SweepPlan& plan) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(plan, &text);
  return text;
}

// What decides the runs: arms, configs, seeds (not jobs, baseline or the command that made it).
std::string DefiningPlanText(sweep::SweepPlan plan) {
  plan.clear_jobs();
  plan.clear_order();
  plan.clear_baseline();
  plan.clear_command();
  for (sweep::SweepArm& arm : *plan.mutable_arm())
    arm.set_config_text(config::NormalizeDefiningConfigText(arm.config_text()));
  return PlanText(plan);
}

// A plan and its arms' configs, parsed.
struct Plan {
  sweep::SweepPlan proto;
  std::vector<config::RunConfig> configs;  // per arm, in order
};

StatusOr<Plan> ReadPlan(const std::string& dir) {
  const std::string path = dir + "/sweep.pbtxt";
  auto text = ReadTextFile(path);
  if (!text.ok()) return Status::NotFound(path + ": not found: " + dir + " holds no sweep");
  sweep::SweepPlan plan;
  if (!google::protobuf::TextFormat::ParseFromString(*text, &plan)) return Status::Corruption(path + ": does not parse");
  if (plan.format_version() != kPlanFormatVersion)
    return Status::InvalidArgument(path + ": plan format " + std::to_string(plan.format_version()) + ", this build reads " +
                                   std::to_string(kPlanFormatVersion));
  if (plan.arm_size() == 0 || plan.seed_size() == 0) return Status::Corruption(path + ": no arms or no seeds");
  Plan out;
  for (const sweep::SweepArm& arm : plan.arm()) {
    if (!ValidArmName(arm.name())) return Status::Corruption(path + ": arm name '" + arm.name() + "'");
    config::RunConfig config;
    if (Status s = config::ParseRunConfigText(arm.config_text(), path + " arm " + arm.name(), &config); !s.ok()) return s;
    config::FillDefaults(&config);  // fields added since the plan was written
    if (Status s = config::ValidateRunConfig(config, path + " arm " + arm.name()); !s.ok()) return s;
    out.configs.push_back(std::move(config));
  }
  out.proto = std::move(plan);
  return out;
}

// One run of the sweep and what the sweep knows of it.
struct Run {
  std::string arm;
  uint64_t seed = 0;
  std::string dir, log;
  config::RunConfig config;  // the arm's, with this seed
  int64_t budget = 0;
  enum class State { kPending, kRunning, kDone, kFailed, kStopped } state = State::kPending;
  bool resume = false;       // continue from its checkpoint
  pid_t pid = -1;
  int cpu = -1;
  // Counted steps at the last progress line. A resumed run first cuts curve.csv back to its checkpoint, so the
  // rate adds only the increases.
  int64_t counted_seen = 0;
  Clock::time_point started;
};

// The last curve.csv row's counted steps and RL return; 0 / NaN without one (or with a curve that does not read).
void LastCurveRow(const std::string& dir, int64_t* counted, double* rl_return) {
  *counted = 0;
  *rl_return = NAN;
  auto text = ReadTextFile(dir + "/curve.csv");
  if (!text.ok()) return;
  auto rows = io::ParseCurveCsv(*text, dir + "/curve.csv");
  if (!rows.ok()) return;
  *counted = rows->back().counted_steps;
  *rl_return = rows->back().rl_return_mean;
}

bool HasCheckpoint(const std::string& dir) {
  for (const char* role : {"reference", "trainer"})
    if (!io::ListCheckpoints(dir + "/checkpoints", role).empty()) return true;
  return false;
}

// Finished: the final row at the budget and the files written after it.
bool Finished(const Run& run) {
  int64_t counted = 0;
  double unused = 0;
  LastCurveRow(run.dir, &counted, &unused);
  if (counted != run.budget || !fs::exists(run.dir + "/final_actor.pb")) return false;
  return !config::IsPopulationAlgorithm(run.config.algorithm()) || fs::exists(run.dir + "/output.json");
}

// Sets run->state / resume from its directory. InvalidArgument if the directory holds a run of another config.
Status Inspect(Run* run) {
  const std::string config_path = run->dir + "/config.pbtxt";
  if (!fs::exists(config_path)) return Status::OK();  // fresh
  auto text = ReadTextFile(config_path);
  config::RunConfig found;
  if (!text.ok() || !config::ParseRunConfigText(*text, config_path, &found).ok()) {
    spdlog::warn("{}: unreadable; the run starts afresh", config_path);
    return Status::OK();
  }
  if (config::DefiningConfigText(found) != config::DefiningConfigText(run->config))
    return Status::InvalidArgument(run->dir + " holds a run of another config than the plan's arm " + run->arm +
                                   " seed " + std::to_string(run->seed) + " (move it away to let the sweep run it)");
  if (Finished(*run)) {
    run->state = Run::State::kDone;
  } else if (HasCheckpoint(run->dir)) {
    run->resume = true;
  } else {
    spdlog::info("{}: unfinished and without a checkpoint; it starts afresh", run->dir);
  }
  return Status::OK();
}

std::string SelfPath() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? "lcerl" : self.string();
}

std::vector<int> AllowedCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof(set), &set) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) cpus.push_back(c);
  if (cpus.empty()) cpus.push_back(0);
  return cpus;
}

// Starts `lcerl train` for run on cpu, its output appended to run->log.
Status Start(Run* run, int cpu, const std::string& self, const std::string& arm_config_path) {
  std::vector<std::string> args = {self, "train"};
  if (run->resume) {
    args.insert(args.end(), {"--resume", run->dir, "--runner", "reference"});
  } else {
    args.insert(args.end(), {"--config", arm_config_path, "--set", "seed=" + std::to_string(run->seed), "--out",
                             run->dir, "--runner", "reference", "--overwrite"});
  }
  const int log_fd = ::open(run->log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd < 0) return Status::IOError(run->log + ": cannot open");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  // A stop signal between fork and exec must reach the run, not the sweep's handler copied into the child: blocked
  // around the fork, back to the default in the child before it is unblocked (delivered then, it ends the child,
  // which has not started anything yet).
  sigset_t stop_signals, previous;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  sigprocmask(SIG_BLOCK, &stop_signals, &previous);
  const pid_t pid = fork();
  if (pid < 0) {
    sigprocmask(SIG_SETMASK, &previous, nullptr);
    ::close(log_fd);
    return Status::Internal("fork failed");
  }
  if (pid == 0) {
    // The child: its own CPU, stopped (with a checkpoint) if the sweep dies, output to the run's log.
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    sigprocmask(SIG_SETMASK, &previous, nullptr);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    sched_setaffinity(0, sizeof(set), &set);
    dup2(log_fd, STDOUT_FILENO);
    dup2(log_fd, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  sigprocmask(SIG_SETMASK, &previous, nullptr);
  ::close(log_fd);
  run->pid = pid;
  run->cpu = cpu;
  run->state = Run::State::kRunning;
  run->started = Clock::now();
  return Status::OK();
}

int Execute(const std::string& dir, const Plan& parsed, int64_t jobs_flag, bool verbose, double progress_seconds) {
  const sweep::SweepPlan& plan = parsed.proto;
  std::error_code ec;
  fs::create_directories(dir + "/logs", ec);
  if (ec) return spdlog::error("{}/logs: cannot create: {}", dir, ec.message()), 1;
  if (Status s = AlsoLogToFile(dir + "/logs/sweep.log"); !s.ok()) spdlog::warn("{}", s.ToString());

  // One sweep per directory. The runs inherit the lock (no O_CLOEXEC), so that a sweep restarted while the runs of
  // one that died are still stopping cannot start them a second time.
  const std::string lock_path = dir + "/sweep.lock";
  const int lock_fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT, 0644);
  if (lock_fd < 0) return spdlog::error("{}: cannot open: {}", lock_path, std::strerror(errno)), 1;
  if (flock(lock_fd, LOCK_EX | LOCK_NB) != 0)
    return spdlog::error("{}: held: another lcerl sweep, or runs of one that stopped, are still working in {}",
                         lock_path, dir), 1;

  std::vector<Run> runs;
  std::map<std::string, std::string> arm_config_paths;
  for (int a = 0; a < plan.arm_size(); ++a) {
    const std::string arm_dir = dir + "/" + plan.arm(a).name();
    fs::create_directories(arm_dir, ec);
    if (ec) return spdlog::error("{}: cannot create: {}", arm_dir, ec.message()), 1;
    arm_config_paths[plan.arm(a).name()] = arm_dir + "/arm.pbtxt";
    if (Status s = WriteTextFileAtomically(arm_dir + "/arm.pbtxt", config::EffectiveConfigText(parsed.configs[a])); !s.ok())
      return spdlog::error("{}", s.ToString()), 1;
  }
  // The plan's order (sweep_plan.proto, Order): seed-major or arm-major.
  const bool arm_major = plan.order() == sweep::SweepPlan::ARMS;
  const int arms = plan.arm_size(), seeds = plan.seed_size();
  for (int k = 0; k < arms * seeds; ++k) {
      const int a = arm_major ? k / seeds : k % arms;
      const uint64_t seed = plan.seed(arm_major ? k % seeds : k / arms);
      const sweep::SweepArm& arm = plan.arm(a);
      Run run;
      run.arm = arm.name();
      run.seed = seed;
      run.dir = dir + "/" + arm.name() + "/seed" + std::to_string(seed);
      run.log = dir + "/logs/" + arm.name() + ".seed" + std::to_string(seed) + ".log";
      run.config = parsed.configs[a];
      run.config.set_seed(seed);
      run.budget = run.config.budget().counted_steps();
      if (Status s = Inspect(&run); !s.ok()) return UsageError(kProgram, s);
      double unused = 0;
      LastCurveRow(run.dir, &run.counted_seen, &unused);
      runs.push_back(std::move(run));
    }
  // Runs under way first (they hold work), then the longest budgets.
  std::stable_sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
    if (a.resume != b.resume) return a.resume;
    return a.budget > b.budget;
  });

  const std::vector<int> cpus = AllowedCpus();
  int64_t jobs = jobs_flag > 0 ? jobs_flag : plan.jobs() > 0 ? plan.jobs() : static_cast<int64_t>(cpus.size());
  std::vector<int> cpu_runs(cpus.size(), 0);  // runs on each CPU (more than one when --jobs exceeds the CPUs)
  const std::string self = SelfPath();
  size_t done_before = 0;
  for (const Run& r : runs) done_before += r.state == Run::State::kDone;
  spdlog::info("sweep {}: {} arms x {} seeds = {} runs, {} already finished; {} at a time on CPUs {}", dir,
               plan.arm_size(), plan.seed_size(), runs.size(), done_before, jobs, [&] {
                 std::string list;
                 for (int c : cpus) list += (list.empty() ? "" : ",") + std::to_string(c);
                 return list;
               }());

  struct sigaction action {};
  action.sa_handler = OnSweepSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  const Clock::time_point start = Clock::now();
  Clock::time_point last_progress = start;
  int64_t made_steps = 0;  // counted steps made by the runs since this process started
  int signals_handled = 0;
  auto running = [&runs] {
    int n = 0;
    for (const Run& r : runs) n += r.state == Run::State::kRunning;
    return n;
  };
  while (true) {
    // Reap.
    int status = 0;
    for (pid_t pid; (pid = waitpid(-1, &status, WNOHANG)) > 0;) {
      for (Run& r : runs) {
        if (r.pid != pid || r.state != Run::State::kRunning) continue;
        const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        for (size_t k = 0; k < cpus.size(); ++k)
          if (cpus[k] == r.cpu && cpu_runs[k] > 0) --cpu_runs[k];
        const double minutes = std::chrono::duration<double>(Clock::now() - r.started).count() / 60;
        if (code == 0 && Finished(r)) {
          r.state = Run::State::kDone;
          int64_t counted = 0;
          double rl = NAN;
          LastCurveRow(r.dir, &counted, &rl);
          spdlog::info("finished {}/seed{} in {:.1f} min: final RL return {:.1f}", r.arm, r.seed, minutes, rl);
        } else if (g_signals.load() > 0) {
          r.state = Run::State::kStopped;
          spdlog::info("stopped {}/seed{} (exit {}); a resume continues it from its checkpoint", r.arm, r.seed, code);
        } else if (code == 130) {
          r.state = Run::State::kFailed;
          spdlog::error("{}/seed{} was stopped from outside the sweep (exit 130); a resume continues it; its log: {}",
                        r.arm, r.seed, r.log);
        } else {
          r.state = Run::State::kFailed;
          spdlog::error("{}/seed{} failed (exit {}) after {:.1f} min; its log: {}", r.arm, r.seed, code, minutes, r.log);
        }
      }
    }
    const int signals = g_signals.load();
    if (signals > signals_handled) {
      for (Run& r : runs)
        if (r.state == Run::State::kRunning) kill(r.pid, signals > 1 ? SIGKILL : SIGTERM);
      if (signals_handled == 0)
        spdlog::warn("interrupted: every running run checkpoints and stops (a second signal kills them at once)");
      signals_handled = signals;
    }
    if (signals == 0) {
      for (Run& r : runs) {
        if (running() >= jobs) break;
        if (r.state != Run::State::kPending) continue;
        // The CPU with the fewest runs (the first of them).
        const size_t k = static_cast<size_t>(std::min_element(cpu_runs.begin(), cpu_runs.end()) - cpu_runs.begin());
        if (Status s = Start(&r, cpus[k], self, arm_config_paths[r.arm]); !s.ok()) {
          r.state = Run::State::kFailed;
          spdlog::error("{}/seed{}: {}", r.arm, r.seed, s.ToString());
          continue;
        }
        ++cpu_runs[k];
        spdlog::info("started {}/seed{} on CPU {}{}", r.arm, r.seed, r.cpu, r.resume ? " (resumed from its checkpoint)" : "");
      }
    }
    const bool any_pending = std::any_of(runs.begin(), runs.end(), [](const Run& r) { return r.state == Run::State::kPending; });
    if (running() == 0 && (signals > 0 || !any_pending)) break;

    const Clock::time_point now = Clock::now();
    if (std::chrono::duration<double>(now - last_progress).count() >= progress_seconds) {
      last_progress = now;
      int64_t left = 0;
      int done = 0, failed = 0, pending = 0;
      std::vector<std::string> lines;
      for (Run& r : runs) {
        int64_t counted = r.state == Run::State::kDone ? r.budget : 0;
        double rl = NAN;
        if (r.state != Run::State::kDone) LastCurveRow(r.dir, &counted, &rl);
        made_steps += std::max<int64_t>(0, counted - r.counted_seen);
        r.counted_seen = counted;
        if (r.state != Run::State::kFailed) left += r.budget - counted;
        done += r.state == Run::State::kDone;
        failed += r.state == Run::State::kFailed;
        pending += r.state == Run::State::kPending;
        if (verbose && r.state == Run::State::kRunning)
          lines.push_back(fmt::format("  {}/seed{} [CPU {}]: {}/{} counted ({:.1f}%), last eval {:.1f}, running {}",
                                      r.arm, r.seed, r.cpu, counted, r.budget, 100.0 * counted / r.budget, rl,
                                      FormatDuration(std::chrono::duration<double>(now - r.started).count())));
      }
      const double elapsed = std::chrono::duration<double>(now - start).count();
      const double rate = made_steps / std::max(elapsed, 1e-9);
      spdlog::info("sweep: {} done, {} running, {} left{}; {:.0f} counted steps/s; ETA {}", done, running(), pending,
                   failed ? fmt::format(", {} failed", failed) : "", rate,
                   rate > 0 ? FormatDuration(left / rate) : std::string("unknown (no curve row yet)"));
      for (const std::string& line : lines) spdlog::info("{}", line);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }

  std::vector<std::string> failed;
  size_t done = 0, stopped = 0;
  for (const Run& r : runs) {
    done += r.state == Run::State::kDone;
    stopped += r.state == Run::State::kStopped || r.state == Run::State::kPending;
    if (r.state == Run::State::kFailed) failed.push_back(r.arm + "/seed" + std::to_string(r.seed) + " (" + r.log + ")");
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  if (g_signals.load() > 0) {
    spdlog::warn("sweep interrupted after {}: {} of {} runs finished, {} to go; `lcerl sweep --resume {}` continues",
                 FormatDuration(elapsed), done, runs.size(), stopped + failed.size(), dir);
    return 130;
  }
  ReportOptions report;
  report.print_markdown = false;
  report.dirs = {dir};
  report.out_dir = dir + "/report";
  report.baseline = plan.baseline();
  const int report_code = RunReport(report);
  for (const std::string& f : failed) spdlog::error("failed: {}", f);
  spdlog::info("sweep {} {} in {}: {} of {} runs finished; report in {}/report/", dir,
               failed.empty() ? "complete" : "incomplete", FormatDuration(elapsed), done, runs.size(), dir);
  if (!failed.empty()) return 1;
  return report_code == 0 ? 0 : 1;
}

}  // namespace

int RunSweepCommand(int argc, char** argv) {
  std::string config_path, seeds_text, out_dir, resume, baseline, order = "seeds", log_level = "info";
  std::vector<std::string> sets, grids, arms;
  int64_t jobs = 0;
  bool verbose = false;
  double progress_seconds = 10;
  ArgParser p(kProgram,
              "Many runs, packed on this host's CPUs: every arm (--arm, or --config alone) times every grid cell\n"
              "(--grid) times every seed, each `lcerl train --runner reference` with one learner thread pinned to\n"
              "its own CPU, in DIR/<arm>/seed<S>/. DIR/sweep.pbtxt keeps the plan: the same command again, or\n"
              "--resume DIR, skips finished runs and continues interrupted ones from their checkpoints. Ctrl-C:\n"
              "every running run checkpoints and stops (exit 130). At the end: `lcerl report DIR` into DIR/report/.\n"
              "--set applies to every arm (after td3.threads=1, before the arm's own settings and the grid's).");
  p.AddString("config", &config_path, "base config (the arm when there is no --arm; the file of an --arm NAME::...)");
  p.AddRepeated("set", &sets, "override a field in every arm: a.b.c=VALUE");
  p.AddRepeated("grid", &grids, "a.b=V1,V2,...: one arm per value (per combination, with several --grid)");
  p.AddRepeated("arm", &arms, "NAME:FILE[:a.b=V;c.d=W]: a named arm (FILE empty = --config)");
  p.AddString("seeds", &seeds_text, "seeds of every arm: A-B, or a list (0,1,5)");
  p.AddString("out", &out_dir, "the sweep directory (keep it outside a source tree)");
  p.AddString("resume", &resume, "continue the sweep in this directory (its own plan)");
  p.AddInt("jobs", &jobs, "runs at once (default: the CPU count)");
  p.AddString("baseline", &baseline, "the arm the report tests every other against (default: the first)");
  p.AddString("order", &order, "seeds (every arm's seed 0 first; default) or arms (every seed of the first arm first)");
  p.AddBool("verbose", &verbose, "a progress line per running run too");
  p.AddDouble("progress-seconds", &progress_seconds, "seconds between progress lines");
  p.AddString("log-level", &log_level, "trace|debug|info|warn|error");
  if (auto exit_code = ParseCommandLine(p, kProgram, argc, argv, 2)) return *exit_code;
  if (Status s = InitLogging("sweep", log_level); !s.ok()) return UsageError(kProgram, s);
  if (jobs < 0) return UsageError(kProgram, Status::InvalidArgument("--jobs must be >= 1"));
  if (!(progress_seconds > 0)) return UsageError(kProgram, Status::InvalidArgument("--progress-seconds must be > 0"));

  Plan plan;
  std::string dir;
  if (!resume.empty()) {
    if (!config_path.empty() || !sets.empty() || !grids.empty() || !arms.empty() || !seeds_text.empty() ||
        !baseline.empty() || order != "seeds")
      return UsageError(kProgram, Status::InvalidArgument(
                                      "--resume takes the sweep's own plan: no --config, --set, --grid, --arm, "
                                      "--seeds, --order or --baseline with it"));
    if (!out_dir.empty() && fs::path(out_dir) != fs::path(resume))
      return UsageError(kProgram, Status::InvalidArgument("--resume " + resume + " works in " + resume + ", not --out " + out_dir));
    auto read = ReadPlan(resume);
    if (!read.ok()) return UsageError(kProgram, read.status());
    plan = std::move(*read);
    dir = resume;
  } else {
    if (out_dir.empty()) return UsageError(kProgram, Status::InvalidArgument("--out DIR is required (or --resume DIR)"));
    auto seeds = ParseSeeds(seeds_text);
    if (!seeds.ok()) return UsageError(kProgram, seeds.status());
    auto made = MakePlan(config_path, sets, arms, grids);
    if (!made.ok()) return UsageError(kProgram, made.status());
    sweep::SweepPlan& proto = *made;
    for (uint64_t s : *seeds) proto.add_seed(s);
    proto.set_jobs(static_cast<int32_t>(jobs));
    if (order != "seeds" && order != "arms")
      return UsageError(kProgram, Status::InvalidArgument("--order must be seeds or arms, got '" + order + "'"));
    proto.set_order(order == "arms" ? sweep::SweepPlan::ARMS : sweep::SweepPlan::SEEDS);
    if (!baseline.empty()) {
      const bool known = std::any_of(proto.arm().begin(), proto.arm().end(),
                                     [&](const sweep::SweepArm& a) { return a.name() == baseline; });
      if (!known) return UsageError(kProgram, Status::InvalidArgument("--baseline " + baseline + ": no such arm"));
      proto.set_baseline(baseline);
    }
    for (int i = 0; i < argc; ++i) proto.add_command(argv[i]);
    dir = out_dir;
    // The same command again resumes; another plan in the same directory is refused.
    if (fs::exists(dir + "/sweep.pbtxt")) {
      auto existing = ReadPlan(dir);
      if (!existing.ok()) return UsageError(kProgram, existing.status());
      if (DefiningPlanText(existing->proto) != DefiningPlanText(proto))
        return UsageError(kProgram, Status::InvalidArgument(
                                        dir + " holds another sweep (its sweep.pbtxt has other arms, configs or "
                                        "seeds): --resume " + dir + " to continue it, or --out another directory"));
      spdlog::info("{} holds this sweep already: resuming it", dir);
      if (existing->proto.baseline() != proto.baseline() || existing->proto.order() != proto.order())
        spdlog::warn("{}/sweep.pbtxt: its own baseline ('{}') and order are kept", dir, existing->proto.baseline());
      plan = std::move(*existing);
    } else {
      std::error_code ec;
      fs::create_directories(dir, ec);
      if (ec) return spdlog::error("{}: cannot create: {}", dir, ec.message()), 1;
      if (Status s = WriteTextFileAtomically(dir + "/sweep.pbtxt", PlanText(proto)); !s.ok())
        return spdlog::error("{}", s.ToString()), 1;
      auto written = ReadPlan(dir);
      if (!written.ok()) return spdlog::error("{}", written.status().ToString()), 1;
      plan = std::move(*written);
    }
  }
  return Execute(dir, plan, jobs, verbose, progress_seconds);
}

}  // namespace lcerl
