// lcerl-topics: watch a live lcerl domain. list | hz TOPIC | echo TOPIC | demo-publish (docs/topics.md).
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <mutex>
#include <set>
#include <thread>

#include "common/dds/demo_samples.h"
#include "common/dds/dynamic_json.h"
#include "common/dds/topic_monitor.h"
#include "common/dds/typed_topic.h"
#include "common/dds/vocabulary.h"
#include "common/util/args.h"
#include "common/util/latency.h"
#include "common/util/log.h"

namespace lcerl {
namespace {

using Clock = std::chrono::steady_clock;
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

dds::ParticipantOptions OptionsFrom(const CommonFlags& flags) {
  dds::ParticipantOptions o;
  o.domain = flags.domain >= 0 ? static_cast<int>(flags.domain) : 42;
  o.discovery_server = flags.discovery_server;
  o.security_dir = flags.security;
  o.role = "topics";
  return o;
}

// Sleeps in small steps so that Ctrl-C ends a command promptly. Returns false once stopped.
bool SleepFor(std::chrono::milliseconds d) {
  const auto until = Clock::now() + d;
  while (!g_stop && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return !g_stop;
}

int RunList(int argc, char** argv) {
  CommonFlags flags;
  double seconds = 3;
  bool json = false, watch = false;
  ArgParser p("lcerl-topics list", "Participants (role, host, process) and topics (type, writers, readers) of a domain.");
  AddCommonFlags(p, &flags);
  p.AddDouble("seconds", &seconds, "how long to listen to discovery before printing");
  p.AddBool("json", &json, "JSON lines instead of a table");
  p.AddBool("watch", &watch, "print again every --seconds until Ctrl-C");
  if (auto exit_code = ParseCommandLine(p, "lcerl-topics list", argc, argv, 2)) return *exit_code;
  if (Status s = InitLogging("topics", flags.log_level); !s.ok()) return UsageError("lcerl-topics list", s);
  auto monitor = dds::TopicMonitor::Create(OptionsFrom(flags));
  if (!monitor.ok()) return spdlog::error("{}", monitor.status().message()), 1;
  do {
    if (!SleepFor(std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000)))) break;
    auto participants = (*monitor)->Participants();
    auto topics = (*monitor)->Topics();
    if (json) {
      for (const auto& q : participants)
        std::printf("{\"participant\":%s,\"role\":%s,\"host\":%s,\"process\":%s,\"guid_prefix\":%s}\n",
                    dds::JsonQuote(q.name).c_str(), dds::JsonQuote(q.role).c_str(), dds::JsonQuote(q.host).c_str(),
                    dds::JsonQuote(q.process).c_str(), dds::JsonQuote(q.guid_prefix).c_str());
      for (const auto& t : topics)
        std::printf("{\"topic\":%s,\"type\":%s,\"writers\":%zu,\"readers\":%zu}\n", dds::JsonQuote(t.name).c_str(),
                    dds::JsonQuote(t.type_name).c_str(), t.writers.size(), t.readers.size());
    } else {
      std::printf("participants (%zu):\n", participants.size());
      std::printf("  %-12s %-20s %-24s %s\n", "ROLE", "HOST", "PROCESS", "NAME");
      for (const auto& q : participants)
        std::printf("  %-12s %-20s %-24s %s\n", q.role.empty() ? "-" : q.role.c_str(),
                    q.host.empty() ? "-" : q.host.c_str(), q.process.empty() ? "-" : q.process.c_str(), q.name.c_str());
      std::printf("topics (%zu):\n", topics.size());
      std::printf("  %-28s %-32s %7s %7s\n", "TOPIC", "TYPE", "WRITERS", "READERS");
      for (const auto& t : topics)
        std::printf("  %-28s %-32s %7zu %7zu\n", t.name.c_str(), t.type_name.c_str(), t.writers.size(),
                    t.readers.size());
    }
    std::fflush(stdout);
  } while (watch && !g_stop);
  return 0;
}

int RunHz(int argc, char** argv) {
  CommonFlags flags;
  std::string topic;
  double seconds = 0, window = 1, wait = 10;
  bool json = false;
  ArgParser p("lcerl-topics hz", "Sample rate and bandwidth of one topic, printed every --window seconds.");
  p.AddPositional("TOPIC", &topic, "topic name, e.g. lcerl/transitions");
  AddCommonFlags(p, &flags);
  p.AddDouble("window", &window, "seconds per report");
  p.AddDouble("seconds", &seconds, "stop after this many seconds (0 = until Ctrl-C)");
  p.AddDouble("wait", &wait, "seconds to wait for a writer of the topic");
  p.AddBool("json", &json, "JSON lines");
  if (auto exit_code = ParseCommandLine(p, "lcerl-topics hz", argc, argv, 2)) return *exit_code;
  if (window <= 0) return UsageError("lcerl-topics hz", Status::InvalidArgument("--window must be > 0"));
  if (Status s = InitLogging("topics", flags.log_level); !s.ok()) return UsageError("lcerl-topics hz", s);
  auto monitor = dds::TopicMonitor::Create(OptionsFrom(flags));
  if (!monitor.ok()) return spdlog::error("{}", monitor.status().message()), 1;
  std::atomic<uint64_t> samples{0}, bytes{0};
  Status s = (*monitor)->Subscribe(
      topic, [&](auto*, const auto&, uint32_t size) { samples += 1, bytes += size; },
      std::chrono::milliseconds(static_cast<int64_t>(wait * 1000)));
  if (!s.ok()) return spdlog::error("{}", s.message()), 1;
  const auto start = Clock::now();
  auto last = start;
  uint64_t last_samples = 0, last_bytes = 0;
  while (SleepFor(std::chrono::milliseconds(static_cast<int64_t>(window * 1000)))) {
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    const uint64_t n = samples.load(), b = bytes.load();
    const double rate = (n - last_samples) / dt, bandwidth = (b - last_bytes) / dt;
    if (json)
      std::printf("{\"topic\":%s,\"rate_hz\":%.6g,\"bytes_per_s\":%.6g,\"samples\":%llu,\"window_s\":%.6g}\n",
                  dds::JsonQuote(topic).c_str(), rate, bandwidth, static_cast<unsigned long long>(n), dt);
    else
      std::printf("%s: %.1f msg/s, %.3f MB/s (%llu samples)\n", topic.c_str(), rate, bandwidth / 1e6,
                  static_cast<unsigned long long>(n));
    std::fflush(stdout);
    last = now, last_samples = n, last_bytes = b;
    if (seconds > 0 && std::chrono::duration<double>(now - start).count() >= seconds) break;
  }
  return 0;
}

int RunEcho(int argc, char** argv) {
  CommonFlags flags;
  std::string topic;
  int64_t count = 0;
  double wait = 10;
  bool full = false, json = false;
  ArgParser p("lcerl-topics echo",
              "Prints each sample of TOPIC as one JSON line, decoded from the type information on the wire.\n"
              "Arrays longer than 16 are summarized as {len,min,max,mean} unless --full. Floating-point numbers\n"
              "are rounded to 6 significant digits for reading; --json prints them exactly, for scripts.");
  p.AddPositional("TOPIC", &topic, "topic name, e.g. lcerl/status/learner");
  AddCommonFlags(p, &flags);
  p.AddInt("count", &count, "stop after this many samples (0 = until Ctrl-C)");
  p.AddBool("full", &full, "print arrays in full");
  p.AddBool("json", &json, "exact JSON lines (every float to its last digit)");
  p.AddDouble("wait", &wait, "seconds to wait for a writer of the topic");
  if (auto exit_code = ParseCommandLine(p, "lcerl-topics echo", argc, argv, 2)) return *exit_code;
  if (Status s = InitLogging("topics", flags.log_level); !s.ok()) return UsageError("lcerl-topics echo", s);
  auto monitor = dds::TopicMonitor::Create(OptionsFrom(flags));
  if (!monitor.ok()) return spdlog::error("{}", monitor.status().message()), 1;
  std::mutex out_mu;
  std::atomic<int64_t> printed{0};
  dds::JsonOptions json_options;
  json_options.full = full;
  json_options.significant_digits = json ? 0 : 6;
  Status s = (*monitor)->Subscribe(
      topic,
      [&](auto* sample, const auto& type, uint32_t) {
        if (count > 0 && printed.load() >= count) return;
        const std::string line = dds::DynamicToJson(sample, type, json_options);
        std::lock_guard<std::mutex> lock(out_mu);
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
        if (++printed >= count && count > 0) g_stop = true;
      },
      std::chrono::milliseconds(static_cast<int64_t>(wait * 1000)));
  if (!s.ok()) return spdlog::error("{}", s.message()), 1;
  while (SleepFor(std::chrono::milliseconds(100))) {
  }
  return 0;
}

// Writes sample i of a demo generator on one topic; returns false on back-pressure.
struct DemoTopic {
  std::string name;
  std::function<Status(uint64_t)> publish;
  std::function<int()> matched;
  std::function<bool(std::chrono::milliseconds)> flush;
};

template <typename Msg>
Status AddDemo(dds::Participant& participant, dds::TopicId id, std::function<Msg(uint64_t)> make,
               std::vector<DemoTopic>& out, std::vector<std::shared_ptr<void>>& keep) {
  auto writer = dds::TopicWriter<Msg>::Create(participant, id);
  if (!writer.ok()) return writer.status();
  std::shared_ptr<dds::TopicWriter<Msg>> w(std::move(*writer));
  keep.push_back(w);
  out.push_back({std::string(dds::Info(id).name), [w, make](uint64_t i) { return w->Write(make(i)); },
                 [w] { return w->matched_readers(); }, [w](auto t) { return w->WaitForAcknowledgments(t); }});
  return Status::OK();
}

int RunDemoPublish(int argc, char** argv) {
  CommonFlags flags;
  std::string run_id = "demo", only_topic;
  double rate = 10, wait_readers_s = 0;
  int64_t count = 0, batch = 64, wait_readers = 0;
  ArgParser p("lcerl-topics demo-publish",
              "Publishes every lcerl topic with synthetic samples (common/dds/demo_samples.h), for trying the\n"
              "monitor alone and for tests. Sample i of each topic is a pure function of (run id, i).");
  AddCommonFlags(p, &flags);
  p.AddString("run-id", &run_id, "run id carried by every sample");
  p.AddString("topic", &only_topic, "publish only this topic (default: all)");
  p.AddDouble("rate", &rate, "samples per second per topic (0 = as fast as back-pressure allows)");
  p.AddInt("count", &count, "samples per topic, then wait for acknowledgments and exit (0 = until Ctrl-C)");
  p.AddInt("batch", &batch, "transitions per TransitionBatch");
  p.AddInt("wait-readers", &wait_readers, "before publishing, wait until each writer has this many readers");
  p.AddDouble("wait-readers-seconds", &wait_readers_s, "give up waiting for readers after this long (0 = 30 s)");
  if (auto exit_code = ParseCommandLine(p, "lcerl-topics demo-publish", argc, argv, 2)) return *exit_code;
  if (batch <= 0 || batch > 4096)
    return UsageError("lcerl-topics demo-publish", Status::InvalidArgument("--batch must be in [1, 4096]"));
  if (Status s = InitLogging("demo", flags.log_level); !s.ok()) return UsageError("lcerl-topics demo-publish", s);
  dds::ParticipantOptions options = OptionsFrom(flags);
  options.role = "demo";
  auto participant = dds::Participant::Create(options);
  if (!participant.ok()) return spdlog::error("{}", participant.status().message()), 1;
  dds::Participant& part = **participant;

  std::vector<DemoTopic> topics;
  std::vector<std::shared_ptr<void>> keep;
  const uint32_t b = static_cast<uint32_t>(batch);
  using namespace dds;
  Status s;
  auto want = [&](TopicId id) { return only_topic.empty() || only_topic == Info(id).name; };
  if (want(TopicId::kWeights))
    s = AddDemo<msg::ActorWeights>(part, TopicId::kWeights, [&](uint64_t i) { return DemoActorWeights(run_id, i); }, topics, keep);
  if (s.ok() && want(TopicId::kActors))
    s = AddDemo<msg::ActorWeights>(part, TopicId::kActors, [&](uint64_t i) { return DemoActorWeights(run_id, i + 500, {376, 256, 256, 17}); }, topics, keep);
  if (s.ok() && want(TopicId::kTransitions))
    s = AddDemo<msg::TransitionBatch>(part, TopicId::kTransitions, [&, b](uint64_t i) { return DemoTransitionBatch(run_id, i, b); }, topics, keep);
  if (s.ok() && want(TopicId::kTasks))
    s = AddDemo<msg::Task>(part, TopicId::kTasks, [&](uint64_t i) { return DemoTask(run_id, i); }, topics, keep);
  if (s.ok() && want(TopicId::kTaskResults))
    s = AddDemo<msg::TaskResult>(part, TopicId::kTaskResults, [&](uint64_t i) { return DemoTaskResult(run_id, i); }, topics, keep);
  if (s.ok() && want(TopicId::kStateRequests))
    s = AddDemo<msg::StateSampleRequest>(part, TopicId::kStateRequests, [&](uint64_t i) { return DemoStateSampleRequest(run_id, i); }, topics, keep);
  if (s.ok() && want(TopicId::kStateReplies))
    s = AddDemo<msg::StateSampleReply>(part, TopicId::kStateReplies, [&](uint64_t i) { return DemoStateSampleReply(run_id, i); }, topics, keep);
  if (s.ok() && want(TopicId::kSgdRequests))
    s = AddDemo<msg::SgdChildRequest>(part, TopicId::kSgdRequests, [&](uint64_t i) { return DemoSgdChildRequest(run_id, i); }, topics, keep);
  if (s.ok() && want(TopicId::kLearnerCommands))
    s = AddDemo<msg::LearnerCommand>(part, TopicId::kLearnerCommands, [&](uint64_t i) { return DemoLearnerCommand(run_id, i); }, topics, keep);
  if (s.ok() && want(TopicId::kLearnerReports))
    s = AddDemo<msg::LearnerReport>(part, TopicId::kLearnerReports, [&](uint64_t i) { return DemoLearnerReport(run_id, i); }, topics, keep);
  if (s.ok() && want(TopicId::kControl))
    s = AddDemo<msg::RunControl>(part, TopicId::kControl, [&](uint64_t i) { return DemoRunControl(run_id, i); }, topics, keep);
  if (s.ok() && want(TopicId::kLearnerStatus))
    s = AddDemo<msg::LearnerStatus>(part, TopicId::kLearnerStatus, [&](uint64_t i) { return DemoLearnerStatus(run_id, i); }, topics, keep);
  if (s.ok() && want(TopicId::kWorkerStatus))
    s = AddDemo<msg::WorkerStatus>(part, TopicId::kWorkerStatus, [&](uint64_t i) { return DemoWorkerStatus(run_id, i); }, topics, keep);
  if (s.ok() && want(TopicId::kCoordinatorStatus))
    s = AddDemo<msg::CoordinatorStatus>(part, TopicId::kCoordinatorStatus, [&](uint64_t i) { return DemoCoordinatorStatus(run_id, i); }, topics, keep);
  if (!s.ok()) return spdlog::error("{}", s.message()), 1;
  if (topics.empty())
    return UsageError("lcerl-topics demo-publish", Status::InvalidArgument("--topic '" + only_topic + "' is not an lcerl topic"));

  if (wait_readers > 0) {
    const auto timeout = std::chrono::milliseconds(static_cast<int64_t>((wait_readers_s > 0 ? wait_readers_s : 30) * 1000));
    for (const DemoTopic& t : topics)
      if (!WaitUntil([&] { return g_stop || t.matched() >= wait_readers; }, timeout))
        return spdlog::error("{}: no {} reader(s) within the timeout", t.name, wait_readers), 1;
  }
  spdlog::info("publishing {} topic(s) on domain {} as run '{}'", topics.size(), options.domain, run_id);
  const auto period = rate > 0 ? std::chrono::duration<double>(1.0 / rate) : std::chrono::duration<double>(0);
  auto next = Clock::now();
  for (uint64_t i = 0; !g_stop && (count == 0 || i < static_cast<uint64_t>(count)); ++i) {
    for (const DemoTopic& t : topics) {
      // Back-pressure: a reliable history that stays full makes Write() time out; retry the same sample.
      while (!g_stop && !t.publish(i).ok()) {
      }
    }
    if (rate > 0) {
      next += std::chrono::duration_cast<Clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
  }
  for (const DemoTopic& t : topics) t.flush(std::chrono::milliseconds(10000));
  return 0;
}

// One RunControl sample to every role of a run: STOP, PAUSE, RESUME or CHECKPOINT (a lockstep run takes one at its
// next point between two RL episodes). Returns once the roles have it: the topic is volatile and discovery finds
// the run's processes one at a time, so a role matched after a write would never see it. The same sample (same
// command_id: roles apply it once) is therefore written again whenever a new reader matches, until every matched
// reader acknowledged, none has joined for a second, at least as many readers matched as the run has roles
// (each role publishes a status sample about once a second: the roles heard so far, after listening for two
// seconds), and, for PAUSE and RESUME, the run's coordinator reports the new phase in its status. (A one-second
// quiet period alone was not enough: on a loaded host a CHECKPOINT reached one worker and was reported sent.)
int RunControlCommand(int argc, char** argv) {
  CommonFlags flags;
  std::string command, run_id;
  double wait_s = 30;
  ArgParser p("lcerl-topics control",
              "Sends run control to a live run: STOP, PAUSE, RESUME or CHECKPOINT. The run id is in every status\n"
              "sample (lcerl-topics echo lcerl/status/coordinator) and in the launcher's \"run <id> on domain\" line.\n"
              "PAUSE and RESUME return once the run's coordinator reports paused / running.");
  AddCommonFlags(p, &flags);
  p.AddPositional("command", &command, "STOP | PAUSE | RESUME | CHECKPOINT");
  p.AddString("run-id", &run_id, "the run to address (required: other runs ignore it)");
  p.AddDouble("wait-seconds", &wait_s, "wait this long for the run to take the command");
  if (auto exit_code = ParseCommandLine(p, "lcerl-topics control", argc, argv, 2)) return *exit_code;
  if (!dds::IsOneOf(command, dds::control::kAll))
    return UsageError("lcerl-topics control", Status::InvalidArgument("'" + command + "' is not STOP, PAUSE, RESUME or CHECKPOINT"));
  if (run_id.empty()) return UsageError("lcerl-topics control", Status::InvalidArgument("--run-id is required"));
  if (Status s = InitLogging("control", flags.log_level); !s.ok()) return UsageError("lcerl-topics control", s);
  dds::ParticipantOptions options = OptionsFrom(flags);
  options.role = "control";
  auto participant = dds::Participant::Create(options);
  if (!participant.ok()) return spdlog::error("{}", participant.status().message()), 1;
  // What the coordinator says after the write: the phase of its latest status sample, and whether one came. The
  // run's roles, by their status samples: each follows lcerl/control with one reader.
  std::mutex mu;
  bool written = false, heard = false;
  std::string phase;
  std::set<std::string> roles;
  auto status = dds::TopicReader<msg::CoordinatorStatus>::Create(
      **participant, dds::TopicId::kCoordinatorStatus, run_id, [&](const msg::CoordinatorStatus& s) {
        std::lock_guard<std::mutex> lock(mu);
        roles.insert("coordinator " + s.process_id());
        if (!written) return;
        heard = true;
        phase = s.phase();
      });
  if (!status.ok()) return spdlog::error("{}", status.status().message()), 1;
  auto learners = dds::TopicReader<msg::LearnerStatus>::Create(
      **participant, dds::TopicId::kLearnerStatus, run_id, [&](const msg::LearnerStatus& s) {
        std::lock_guard<std::mutex> lock(mu);
        roles.insert("learner " + s.process_id());
      });
  auto workers = dds::TopicReader<msg::WorkerStatus>::Create(
      **participant, dds::TopicId::kWorkerStatus, run_id, [&](const msg::WorkerStatus& s) {
        std::lock_guard<std::mutex> lock(mu);
        roles.insert("worker " + s.worker_id());
      });
  if (!learners.ok() || !workers.ok())
    return spdlog::error("cannot follow the run's status topics"), 1;
  const auto listening_since = Clock::now();
  auto writer = dds::TopicWriter<msg::RunControl>::Create(**participant, dds::TopicId::kControl);
  if (!writer.ok()) return spdlog::error("{}", writer.status().message()), 1;
  const auto wait = std::chrono::milliseconds(static_cast<int64_t>(wait_s * 1000));
  const auto deadline = Clock::now() + wait;
  if (!(*writer)->WaitForReaders(1, wait)) return spdlog::error("no role of any run on this domain to tell"), 1;
  // Hear the run's roles (their status, about 1 Hz) before telling them: a STOP obeyed at once leaves no status to
  // count afterwards. Under DDS Security the readers match before the status arrives.
  (void)dds::WaitUntil([&] {
    std::lock_guard<std::mutex> lock(mu);
    return !roles.empty() || g_stop;
  }, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
  msg::RunControl m;
  m.run_id(run_id);
  m.command_id(static_cast<uint64_t>(RealtimeNs()));
  m.command(command);
  m.issuer("lcerl-topics " + DefaultProcessId());
  // Taken: the coordinator's status shows the command's effect (PAUSE, RESUME) or nothing is to be seen (STOP,
  // CHECKPOINT: the matched readers' acknowledgments are all there is).
  auto taken = [&] {
    std::lock_guard<std::mutex> lock(mu);
    if (command == dds::control::kPause) return heard && phase == "paused";
    if (command == dds::control::kResume) return heard && phase != "paused";
    return true;
  };
  int matched = -1;
  auto stable_since = Clock::now();
  for (;;) {
    if (const int now = (*writer)->matched_readers(); now != matched) {
      if (Status s = (*writer)->Write(m); !s.ok()) return spdlog::error("{}", s.ToString()), 1;
      if (matched >= 0) spdlog::info("{} reader(s) matched: {} written again", now, command);
      matched = now;
      stable_since = Clock::now();
      std::lock_guard<std::mutex> lock(mu);
      written = true;
    }
    const bool acked = (*writer)->WaitForAcknowledgments(std::chrono::milliseconds(50));
    const bool every_role = [&] {
      std::lock_guard<std::mutex> lock(mu);
      return !roles.empty() && matched >= static_cast<int>(roles.size()) &&
             Clock::now() - listening_since >= std::chrono::seconds(2);
    }();
    if (acked && every_role && taken() && Clock::now() - stable_since >= std::chrono::seconds(1)) break;
    if (g_stop) return 130;
    if (Clock::now() >= deadline) {
      std::lock_guard<std::mutex> lock(mu);
      if (!acked) return spdlog::error("{} not acknowledged within {} s", command, wait_s), 1;
      if (roles.empty()) return spdlog::error("no status from any role of run {} within {} s", run_id, wait_s), 1;
      if (matched < static_cast<int>(roles.size()))
        return spdlog::error("{} reached {} control reader(s), the run has {} roles, within {} s", command, matched,
                             roles.size(), wait_s), 1;
      if (!heard) return spdlog::error("no status from the coordinator of run {} within {} s", run_id, wait_s), 1;
      return spdlog::error("the coordinator of run {} still reports phase {} {} s after {}", run_id, phase, wait_s,
                           command), 1;
    }
  }
  spdlog::info("{} sent to run {}", command, run_id);
  return 0;
}

int Main(int argc, char** argv) {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const std::string usage =
      "usage: lcerl-topics list | hz TOPIC | echo TOPIC [--full] | demo-publish | control COMMAND --run-id ID\n"
      "       [--help for each]\n"
      "Monitor a live lcerl DDS domain (common flags: --domain N, --discovery-server HOST:PORT, --security DIR, --log-level L).\n";
  if (argc < 2) return std::fprintf(stderr, "%s", usage.c_str()), 2;
  const std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") return std::printf("%s", usage.c_str()), 0;
  if (command == "list") return RunList(argc, argv);
  if (command == "hz") return RunHz(argc, argv);
  if (command == "echo") return RunEcho(argc, argv);
  if (command == "demo-publish") return RunDemoPublish(argc, argv);
  if (command == "control") return RunControlCommand(argc, argv);
  std::fprintf(stderr, "lcerl-topics: unknown command '%s'\n%s", command.c_str(), usage.c_str());
  return 2;
}

}  // namespace
}  // namespace lcerl

int main(int argc, char** argv) { return lcerl::Main(argc, argv); }
