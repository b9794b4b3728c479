// lcerl: the front command. train | config print | eval (docs/cli.md).
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>

#include <unistd.h>

#include "common/config/config.h"
#include "common/config/config_flags.h"
#include "common/env/registry.h"
#include "common/io/checkpoint_file.h"
#include "common/nn/actor_file.h"
#include "common/nn/malloc_tuning.h"
#include "common/nn/mlp.h"
#include "common/util/args.h"
#include "common/util/log.h"
#include "deploy/cli/eval_command.h"
#include "deploy/cli/render_command.h"
#include "deploy/cli/launcher.h"
#include "deploy/cli/report.h"
#include "deploy/cli/security_command.h"
#include "deploy/cli/sweep.h"
#include "deploy/cli/memg_eval_command.h"
#include "deploy/reference/reference_runner.h"
#include "learner/evaluation.h"

namespace lcerl {
namespace {

// An integer flag the user did not give (no value a user could mean).
constexpr int64_t kFlagUnset = std::numeric_limits<int64_t>::min();

using config::ConfigFlags;

// Set by SIGINT/SIGTERM during an in-process (reference) run: it checkpoints and stops; a second signal ends the
// process at once (the run continues from its last checkpoint).
std::atomic<bool> g_stop_requested{false};
extern "C" void OnStopSignal(int) {
  if (g_stop_requested.exchange(true)) std::_Exit(130);
}

int ConfigPrint(int argc, char** argv) {
  ConfigFlags cf;
  ArgParser p("lcerl config print", "Prints the effective run configuration with every default filled in.");
  cf.AddTo(p);
  if (auto exit_code = ParseCommandLine(p, "lcerl config print", argc, argv, 3)) return *exit_code;
  auto config = cf.Load();
  if (!config.ok()) return UsageError("lcerl config print", config.status());
  std::printf("%s", config::EffectiveConfigText(*config).c_str());
  return 0;
}

// The reference runner delegates TD3, DDPG and SAC configs to the embedded trainer, so it runs every algorithm.
// <out_dir>/launches.jsonl: one line per `lcerl train` of this run directory (the first and every resume): the
// command line, host, project version (git describe at configure time) and start time.
Status AppendLaunchRecord(const std::string& out_dir, int argc, char** argv, bool resumed) {
  std::string json = "{\"command\":[";
  for (int i = 0; i < argc; ++i) {
    json += i ? ",\"" : "\"";
    for (const char* c = argv[i]; *c; ++c) {
      if (*c == '"' || *c == '\\') json += '\\';
      json += *c;
    }
    json += '"';
  }
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  json += std::string("],\"host\":\"") + host + "\",\"version\":\"" + LCERL_VERSION + "\",\"cwd\":\"" +
          std::filesystem::current_path().string() + "\",\"unix_time\":" +
          std::to_string(std::chrono::duration_cast<std::chrono::seconds>(
                             std::chrono::system_clock::now().time_since_epoch()).count()) +
          ",\"resume\":" + (resumed ? "true" : "false") + "}\n";
  std::FILE* f = std::fopen((out_dir + "/launches.jsonl").c_str(), "a");
  if (f == nullptr) return Status::IOError(out_dir + "/launches.jsonl: cannot open");
  std::fputs(json.c_str(), f);
  return std::fclose(f) == 0 ? Status::OK() : Status::IOError(out_dir + "/launches.jsonl: cannot write");
}

int Train(int argc, char** argv) {
  ConfigFlags cf;
  CommonFlags common;
  std::string out_dir, mode, runner, resume, bin_dir;
  int64_t workers = kFlagUnset;  // any given value, negative too, goes to the config check
  bool overwrite = false;
  ArgParser p("lcerl train",
              "A whole run on this host. Runners: service (LCERL's default): a coordinator, a learner and N\n"
              "workers as processes over DDS (docs/service.md); reference: the sequential reference of\n"
              "Algorithm 1 (or ERL's or CEM-RL's loop) in this process (TD3, DDPG and SAC always run the\n"
              "embedded single-process trainer; ERL and CEM-RL run in the reference runner, ERL in the\n"
              "lockstep service with --runner service). Writes config.pbtxt, curve.csv, generations.jsonl,\n"
              "final_actor.pb (and for LCERL, ERL and CEM-RL output.json, best_archive_actor.pb), metrics/,\n"
              "logs/, launches.jsonl and checkpoints/ into --out (default: output_dir of the config); refuses\n"
              "a directory that holds a run unless --overwrite. --resume DIR continues a service run or a\n"
              "reference-runner run (LCERL, ERL, CEM-RL, TD3, DDPG, SAC) from its newest checkpoint (the\n"
              "runner that made it, found from its checkpoints). Ctrl-C or SIGTERM: the run\n"
              "takes a checkpoint first (Ctrl-C again stops at once); exit 130.");
  cf.AddTo(p);
  AddCommonFlags(p, &common);
  p.AddString("out", &out_dir, "output directory");
  p.AddInt("workers", &workers, "rollout workers (service runner; default service.workers)");
  p.AddString("mode", &mode, "lockstep|async (service runner; default service.mode)");
  p.AddString("runner", &runner, "service|reference (default: service for LCERL, reference for ERL/TD3/DDPG/SAC; a resume: the runner of "
              "the run's checkpoints)");
  p.AddString("resume", &resume, "continue the run in this directory from its last checkpoint (its own config)");
  p.AddBool("overwrite", &overwrite, "start afresh in --out even if it holds a run (default: refuse)");
  p.AddString("bin-dir", &bin_dir, "where lcerl-coordinator, -learner and -worker are (default: next to lcerl)");
  if (auto exit_code = ParseCommandLine(p, "lcerl train", argc, argv, 2)) return *exit_code;
  if (Status s = InitLogging("train", common.log_level); !s.ok()) return UsageError("lcerl train", s);
  std::vector<std::string> extra;
  if (workers != kFlagUnset) extra.push_back("service.workers=" + std::to_string(workers));
  if (mode == "lockstep" || mode == "async") extra.push_back(std::string("service.mode=") + (mode == "async" ? "ASYNC" : "LOCKSTEP"));
  else if (!mode.empty()) return UsageError("lcerl train", Status::InvalidArgument("--mode must be lockstep or async"));
  if (!runner.empty() && runner != "reference" && runner != "service")
    return UsageError("lcerl train", Status::InvalidArgument("--runner must be service or reference"));
  if (!resume.empty()) {
    // A resumed run is its own config again (config.pbtxt holds every field); only where it runs may change.
    if (!cf.path.empty() || !cf.overrides.empty() || !cf.task.empty() || !mode.empty() || overwrite)
      return UsageError("lcerl train", Status::InvalidArgument(
                                           "--resume takes the run's own config: no --config, --set, --task, --mode "
                                           "or --overwrite with it"));
    if (!out_dir.empty() && std::filesystem::path(out_dir) != std::filesystem::path(resume))
      return UsageError("lcerl train", Status::InvalidArgument("--resume " + resume + " writes into " + resume +
                                                               ", not --out " + out_dir));
    cf.path = resume + "/config.pbtxt";
    if (!std::filesystem::exists(cf.path))
      return UsageError("lcerl train", Status::NotFound(cf.path + ": not found: " + resume + " holds no run to resume"));
    out_dir = resume;
  }
  auto config = cf.Load(extra);
  if (!config.ok()) return UsageError("lcerl train", config.status());
  if (out_dir.empty()) out_dir = config->output_dir();
  if (resume.empty() && !overwrite && std::filesystem::exists(out_dir + "/config.pbtxt"))
    return UsageError("lcerl train", Status::InvalidArgument(
                                         out_dir + " holds a run: --resume " + out_dir + " to continue it, --overwrite "
                                         "to start it afresh, or --out another directory"));
  const config::Algorithm algorithm = config->algorithm();
  const bool lcerl = algorithm == config::LCERL, population = config::IsPopulationAlgorithm(algorithm);
  // A resume continues under the runner whose checkpoints the run directory holds (the reference runner's first,
  // when there are both).
  const std::string checkpoint_dir = out_dir + "/checkpoints";
  const bool reference_checkpoints = !resume.empty() && !io::ListCheckpoints(checkpoint_dir, "reference").empty();
  const bool service_checkpoints = !resume.empty() && !io::ListCheckpoints(checkpoint_dir, "coordinator").empty();
  if (!resume.empty() && population && !reference_checkpoints && !service_checkpoints)
    return UsageError("lcerl train", Status::NotFound(checkpoint_dir + ": no checkpoint: " + resume + " cannot be "
                                                      "continued (--overwrite starts it afresh)"));
  if (runner.empty()) runner = !reference_checkpoints && (service_checkpoints || lcerl) ? "service" : "reference";
  if (runner == "service" && !config::ServiceRuns(algorithm))
    return UsageError("lcerl train", Status::InvalidArgument(
                                         "--runner service runs LCERL and ERL configs; " +
                                         config::Algorithm_Name(algorithm) +
                                         (population ? " runs in the reference runner for now (--runner reference)"
                                                     : " runs in the embedded trainer (--runner reference)")));
  if (runner == "service" && !lcerl && config->service().mode() == config::ASYNC)
    return UsageError("lcerl train", Status::InvalidArgument(config::Algorithm_Name(algorithm) +
                                                             " needs service.mode LOCKSTEP (async mode runs LCERL "
                                                             "only)"));

  std::error_code ec;
  if (overwrite)  // what a resume would read, or a new run would append to
    for (const char* sub : {"checkpoints", "metrics", "logs"}) std::filesystem::remove_all(out_dir + "/" + sub, ec);
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return spdlog::error("{}: cannot create: {}", out_dir, ec.message()), 1;
  if (Status s = AppendLaunchRecord(out_dir, argc, argv, !resume.empty()); !s.ok()) spdlog::warn("{}", s.ToString());
  // This process's own lines (the launcher's progress, or the whole in-process run) beside the children's logs.
  std::filesystem::create_directories(out_dir + "/logs", ec);
  if (Status s = AlsoLogToFile(out_dir + "/logs/train.log"); !s.ok()) spdlog::warn("{}", s.ToString());
  spdlog::info("{} on {} for {} counted steps (seed {}, {} runner), writing {}",
               config::Algorithm_Name(config->algorithm()), config->task().name(), config->budget().counted_steps(),
               config->seed(), runner, out_dir);
  const auto start = std::chrono::steady_clock::now();
  if (runner == "service") {
    launcher::LaunchOptions options;
    if (!cf.path.empty()) options.config_args = {"--config", cf.path};
    for (const std::string& set : cf.overrides) options.config_args.insert(options.config_args.end(), {"--set", set});
    if (!cf.task.empty()) options.config_args.insert(options.config_args.end(), {"--task", cf.task});
    for (const std::string& set : extra) options.config_args.insert(options.config_args.end(), {"--set", set});
    options.config = *config;
    options.out_dir = out_dir;
    options.domain = static_cast<int>(common.domain);
    options.discovery_server = common.discovery_server;
    options.security_dir = common.security;
    options.log_level = common.log_level;
    options.bin_dir = bin_dir;
    options.resume = !resume.empty();
    std::string failure;
    switch (launcher::Launch(options, &failure)) {
      case launcher::Outcome::kCompleted: break;
      case launcher::Outcome::kInterrupted: return spdlog::warn("interrupted; every child stopped"), 130;
      case launcher::Outcome::kFailed: return spdlog::error("{}", failure), 1;
    }
  } else {
    nn::TuneMallocForTraining();
    std::signal(SIGINT, OnStopSignal);
    std::signal(SIGTERM, OnStopSignal);
    const Status s = reference::RunReference(*config, out_dir, !resume.empty(), &g_stop_requested);
    if (s.code() == Status::Code::kCancelled) return spdlog::warn("interrupted: {}", s.message()), 130;
    if (!s.ok()) return spdlog::error("{}", s.ToString()), 1;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  spdlog::info("done in {:.0f} s; learning curve in {}/curve.csv", seconds, out_dir);
  return 0;
}

int Main(int argc, char** argv) {
  const char* usage =
      "usage: lcerl train --config FILE [--set a.b=V ...] [--out DIR] [--workers N] [--runner service|reference]\n"
      "       lcerl config print --config FILE [--set a.b=V ...]\n"
      "       lcerl eval --actor FILE --task T --episodes E [--seed S] [--config RUN/config.pbtxt]\n"
      "                  [--record-states FILE.csv]\n"
      "       lcerl eval --actor FILE|--baseline rule --task MEMG-v0 --split test [--config RUN/config.pbtxt]\n"
      "                  [--out DIR]\n"
      "       lcerl render --actor FILE --task T --out FILE.mp4|.gif|.png [--seed S] [--episodes E]\n"
      "                    [--config RUN/config.pbtxt] [--width W] [--height H] [--fps F] [--frame-every K]\n"
      "                    [--max-steps N]\n"
      "       lcerl sweep --config FILE [--set a.b=V ...] [--grid a.b=V1,V2 ...] [--arm NAME:FILE[:a.b=V;...] ...]\n"
      "                   --seeds A-B --out DIR [--jobs N] [--baseline ARM] [--verbose]\n"
      "       lcerl sweep --resume DIR [--jobs N] [--verbose]\n"
      "       lcerl report DIR... [--out DIR] [--baseline ARM]\n"
      "       lcerl security init DIR [--roles ...] [--days N] | add-worker DIR NAME | check DIR\n"
      "LCERL (late-start clustering evolutionary RL) and its TD3/DDPG/SAC/ERL baselines. --help on each command.\n";
  if (argc < 2) return std::fprintf(stderr, "%s", usage), 2;
  const std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") return std::printf("%s", usage), 0;
  if (command == "train") return Train(argc, argv);
  if (command == "eval") return RunEvalCommand(argc, argv);
  if (command == "render") return RunRenderCommand(argc, argv);
  if (command == "report") return RunReportCommand(argc, argv);
  if (command == "sweep") return RunSweepCommand(argc, argv);
  if (command == "security") return RunSecurityCommand(argc, argv);
  if (command == "config") {
    const std::string sub = argc >= 3 ? argv[2] : "";
    if (sub == "print") return ConfigPrint(argc, argv);
    const char* config_usage =
        "usage: lcerl config print --config FILE [--set a.b=V ...]\n"
        "Prints the effective run config (every field, defaults filled in) after the config check.\n";
    if (sub == "--help" || sub == "-h") return std::printf("%s", config_usage), 0;
    std::fprintf(stderr, "lcerl config: %s\n%s",
                 sub.empty() ? "a subcommand is needed" : ("unknown subcommand '" + sub + "'").c_str(), config_usage);
    return 2;
  }
  std::fprintf(stderr, "lcerl: unknown command '%s'\n%s", command.c_str(), usage);
  return 2;
}

}  // namespace
}  // namespace lcerl

int main(int argc, char** argv) { return lcerl::Main(argc, argv); }
