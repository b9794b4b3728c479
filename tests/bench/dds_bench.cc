// lcerl-bench dds-weights / dds-transitions: the project's real DDS path (common/dds wrappers, the topics' own
// QoS, SHM + UDP participants) between separate processes on one host.
//
// The parent publishes; each subscriber is a child process (`lcerl-bench dds-sub`, spawned from /proc/self/exe)
// that records, per accepted sample, its key (version or sequence number), size, publish time and receive time,
// both CLOCK_REALTIME (one host, one clock). Protocol over two pipes:
//   child stdout: "ready" once its reader matched the writer; after stdin closes, "records N" and N lines
//                 "key count publish_ns receive_ns", then "done".
//   child stdin:  closed by the parent when publishing is over (also when the parent dies: children never
//                 outlive it).
// The parent splits the records by repetition (key ranges) and reports the median over repetitions.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/demo_samples.h"
#include "common/dds/participant.h"
#include "common/dds/typed_topic.h"
#include "common/util/args.h"
#include "common/util/log.h"
#include "tests/bench/benches.h"

extern char** environ;

namespace lcerl::bench {
namespace {

using SteadyClock = std::chrono::steady_clock;

int64_t RealtimeNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Nearest-rank percentile (q in [0, 1]) of unsorted values; 0 for none.
double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  size_t rank = static_cast<size_t>(q * static_cast<double>(v.size()) + 0.999999);
  rank = std::clamp<size_t>(rank, 1, v.size());
  return v[rank - 1];
}

// What a subscriber saw of one sample.
struct Record {
  uint64_t key = 0;    // ActorWeights.version or TransitionBatch.sequence_number
  uint64_t count = 0;  // transitions in the batch (1 for weights)
  int64_t publish_ns = 0;
  int64_t receive_ns = 0;
};

// ---------------------------------------------------------------- the subscriber child (dds-sub)

// Blocks until the parent closes our stdin: the end of publishing (or the parent's death).
void WaitForStdinEof() {
  char buf[256];
  while (read(STDIN_FILENO, buf, sizeof(buf)) > 0) {
  }
}

void PrintRecords(const std::vector<Record>& records) {
  std::printf("records %zu\n", records.size());
  for (const Record& r : records)
    std::printf("%llu %llu %lld %lld\n", static_cast<unsigned long long>(r.key),
                static_cast<unsigned long long>(r.count), static_cast<long long>(r.publish_ns),
                static_cast<long long>(r.receive_ns));
  std::printf("done\n");
  std::fflush(stdout);
}

// Joins, waits for the writer, says "ready", records until stdin closes, then reports.
template <typename Msg>
int Subscribe(dds::Participant& participant, dds::TopicId topic, const std::string& run_id,
              Record (*record_of)(const Msg&)) {
  std::mutex mu;
  std::vector<Record> records;
  records.reserve(1 << 16);
  auto reader = dds::TopicReader<Msg>::Create(participant, topic, run_id, [&](const Msg& m) {
    Record r = record_of(m);
    r.receive_ns = RealtimeNs();  // first thing after Validate(): what role code would see
    std::lock_guard<std::mutex> lock(mu);
    records.push_back(r);
  });
  if (!reader.ok()) {
    std::printf("error %s\n", reader.status().ToString().c_str());
    return 1;
  }
  if (!(*reader)->WaitForWriters(1, std::chrono::seconds(20))) {
    std::printf("error no writer matched within 20 s\n");
    return 1;
  }
  std::printf("ready\n");
  std::fflush(stdout);
  WaitForStdinEof();
  reader->reset();  // no callback runs after this
  PrintRecords(records);
  return 0;
}

Record WeightsRecord(const msg::ActorWeights& m) {
  return Record{m.version(), 1, m.publish_time_ns(), 0};
}
Record TransitionsRecord(const msg::TransitionBatch& m) {
  return Record{m.sequence_number(), m.count(), m.publish_time_ns(), 0};
}

// ---------------------------------------------------------------- children, seen from the parent

struct Child {
  pid_t pid = -1;
  int to_child = -1;            // its stdin
  std::FILE* from_child = nullptr;  // its stdout
};

// posix_spawn of ourselves as `lcerl-bench dds-sub ARGS...` with both pipes; stderr is shared (logs).
StatusOr<Child> SpawnSubscriber(const std::vector<std::string>& args) {
  int in_pipe[2], out_pipe[2];
  if (pipe2(in_pipe, O_CLOEXEC) != 0) return Status::IOError("pipe failed");
  if (pipe2(out_pipe, O_CLOEXEC) != 0) {
    close(in_pipe[0]);
    close(in_pipe[1]);
    return Status::IOError("pipe failed");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // dup2 clears O_CLOEXEC on the new descriptors; the originals close at exec (and other children's pipes too,
  // so a child's stdin sees EOF as soon as the parent closes its end).
  posix_spawn_file_actions_adddup2(&actions, in_pipe[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  std::vector<std::string> all = {"lcerl-bench", "dds-sub"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(in_pipe[0]);
  close(out_pipe[1]);
  if (rc != 0) {
    close(in_pipe[1]);
    close(out_pipe[0]);
    return Status::IOError("posix_spawn of /proc/self/exe failed");
  }
  Child child;
  child.pid = pid;
  child.to_child = in_pipe[1];
  child.from_child = fdopen(out_pipe[0], "r");
  return child;
}

std::string ReadLine(std::FILE* f) {
  char* line = nullptr;
  size_t cap = 0;
  const ssize_t n = getline(&line, &cap, f);
  std::string s = n > 0 ? std::string(line, static_cast<size_t>(n)) : std::string();
  std::free(line);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

// Closes the child's stdin (its cue to report), reads its records, reaps it.
StatusOr<std::vector<Record>> FinishChild(Child& child) {
  if (child.to_child >= 0) close(child.to_child);
  child.to_child = -1;
  std::vector<Record> records;
  std::string line = ReadLine(child.from_child);
  size_t n = 0;
  const bool header_ok = std::sscanf(line.c_str(), "records %zu", &n) == 1;
  for (size_t i = 0; header_ok && i < n; ++i) {
    unsigned long long key, count;
    long long pub, rx;
    if (std::fscanf(child.from_child, "%llu %llu %lld %lld", &key, &count, &pub, &rx) != 4) break;
    records.push_back(Record{key, count, pub, rx});
  }
  std::fclose(child.from_child);
  child.from_child = nullptr;
  int wstatus = 0;
  waitpid(child.pid, &wstatus, 0);
  child.pid = -1;
  if (!header_ok) return Status::Internal("subscriber reported '" + line + "'");
  if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0) return Status::Internal("subscriber exited abnormally");
  return records;
}

// Owns the children: whatever happens, they get EOF on stdin and are reaped when this goes away.
class Subscribers {
 public:
  ~Subscribers() {
    for (Child& c : children_)
      if (c.pid > 0) (void)FinishChild(c);
  }
  Status Spawn(int n, const std::vector<std::string>& args) {
    for (int i = 0; i < n; ++i) {
      auto child = SpawnSubscriber(args);
      if (!child.ok()) return child.status();
      children_.push_back(*child);
    }
    return Status::OK();
  }
  // Every child's "ready" line (each waits at most 20 s for the writer, then reports an error).
  Status WaitReady() {
    for (Child& c : children_) {
      const std::string line = ReadLine(c.from_child);
      if (line != "ready") return Status::Unavailable("subscriber " + std::to_string(c.pid) + ": '" + line + "'");
    }
    return Status::OK();
  }
  // Per child, everything it recorded.
  StatusOr<std::vector<std::vector<Record>>> Finish() {
    std::vector<std::vector<Record>> all;
    for (Child& c : children_) {
      auto records = FinishChild(c);
      if (!records.ok()) return records.status();
      all.push_back(std::move(*records));
    }
    return all;
  }

 private:
  std::vector<Child> children_;
};

// ---------------------------------------------------------------- shared by both benches

struct CommonArgs {
  int64_t domain = 150;
  int64_t reps = 3;
  bool json = false;
  std::string security;  // DDS Security root (`lcerl security init`); empty: unsecured

  void AddTo(ArgParser& parser) {
    parser.AddInt("reps", &reps, "repetitions; the median of each figure is reported");
    parser.AddInt("domain", &domain, "DDS domain (non-default, not shared with tests)");
    parser.AddBool("json", &json, "one JSON object on stdout");
    parser.AddString("security", &security, "DDS Security root: the publisher and subscribers use its identities");
  }
  // The subscriber children's flags: the topic's run, domain and security.
  std::vector<std::string> SubscriberArgs(const std::string& topic, const std::string& run_id) const {
    std::vector<std::string> args{"--topic", topic, "--run-id", run_id, "--domain", std::to_string(domain)};
    if (!security.empty()) args.insert(args.end(), {"--security", security});
    return args;
  }
};

std::string UniqueRunId(const char* what) {
  return std::string("bench-") + what + "-" + std::to_string(getpid()) + "-" + std::to_string(RealtimeNs() % 1000000);
}

// identity: the security identity it writes as (each topic's writer role), when security is on.
StatusOr<std::unique_ptr<dds::Participant>> MakeParticipant(int64_t domain, const std::string& role,
                                                            const std::string& security = "",
                                                            const std::string& identity = "monitor") {
  dds::ParticipantOptions options;
  options.domain = static_cast<int>(domain);
  options.role = role;
  options.security_dir = security;
  options.security_identity = identity;
  return dds::Participant::Create(options);
}

// One repetition as the writer saw it: the keys it wrote and when the first was published.
struct Rep {
  uint64_t first_key = 0, end_key = 0;  // [first, end)
  int64_t first_publish_ns = 0;
  int64_t backpressure_events = 0;
  int64_t backpressure_ns = 0;  // time spent in Write() calls that returned Unavailable
  int64_t backpressure_max_ns = 0;
};

// Latencies (ms) of the records of rep, and the last receive time among them.
void Collect(const std::vector<Record>& records, const Rep& rep, std::vector<double>* latencies_ms,
             uint64_t* received, uint64_t* transitions, int64_t* last_receive_ns) {
  for (const Record& r : records) {
    if (r.key < rep.first_key || r.key >= rep.end_key) continue;
    latencies_ms->push_back(1e-6 * static_cast<double>(r.receive_ns - r.publish_ns));
    ++*received;
    *transitions += r.count;
    *last_receive_ns = std::max(*last_receive_ns, r.receive_ns);
  }
}

// Sleeps until the i-th tick of a rate_hz schedule (no-op when unpaced).
void Pace(SteadyClock::time_point start, int64_t i, double rate_hz) {
  if (rate_hz <= 0) return;
  std::this_thread::sleep_until(start + std::chrono::nanoseconds(static_cast<int64_t>(1e9 * i / rate_hz)));
}

// ---------------------------------------------------------------- dds-weights

struct WeightsFigures {
  double received = 0, received_min = 0, p50_ms = 0, p99_ms = 0, msgs_per_s = 0;
};

// A rep's figures over all subscribers: pooled latencies; rate = mean received per subscriber over the time
// from the first publication to the last reception (no heartbeat tail, which an ack wait would add).
WeightsFigures WeightsRepFigures(const std::vector<std::vector<Record>>& per_child, const Rep& rep) {
  std::vector<double> latencies;
  double received_sum = 0, received_min = 1e300;
  int64_t last_rx = rep.first_publish_ns;
  for (const auto& records : per_child) {
    uint64_t received = 0, transitions = 0;
    Collect(records, rep, &latencies, &received, &transitions, &last_rx);
    received_sum += static_cast<double>(received);
    received_min = std::min(received_min, static_cast<double>(received));
  }
  WeightsFigures f;
  f.received = received_sum / static_cast<double>(per_child.size());
  f.received_min = received_min;
  f.p50_ms = Percentile(latencies, 0.50);
  f.p99_ms = Percentile(latencies, 0.99);
  const double seconds = 1e-9 * static_cast<double>(last_rx - rep.first_publish_ns);
  f.msgs_per_s = seconds > 0 ? f.received / seconds : 0;
  return f;
}

// Writes samples versions [first, first + n) at rate_hz (0: as fast as Write() returns), then waits for acks.
Rep PublishWeights(dds::TopicWriter<msg::ActorWeights>& writer, msg::ActorWeights& sample, uint64_t first,
                   int64_t n, double rate_hz) {
  Rep rep;
  rep.first_key = first;
  rep.end_key = first + static_cast<uint64_t>(n);
  const SteadyClock::time_point start = SteadyClock::now();
  for (int64_t i = 0; i < n; ++i) {
    Pace(start, i, rate_hz);
    sample.version(first + static_cast<uint64_t>(i));
    sample.publish_time_ns(RealtimeNs());
    if (i == 0) rep.first_publish_ns = sample.publish_time_ns();
    // Keep-last 1 replaces an unacknowledged sample instead of blocking; Unavailable would be a surprise.
    if (!writer.Write(sample).ok()) ++rep.backpressure_events;
  }
  writer.WaitForAcknowledgments(std::chrono::seconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // let the listeners finish the last sample
  return rep;
}

// ---------------------------------------------------------------- dds-transitions

struct TransitionFigures {
  double transitions_per_s = 0, p50_ms = 0, p99_ms = 0, lost = 0, backpressure = 0, backpressure_ms = 0,
         backpressure_max_ms = 0;
};

// Writes batches [first, first + n): each Write() blocks while the keep-all history is full and returns
// Unavailable after kStreamBlockingMs; then we count it and retry the same batch (what a worker does).
Rep PublishTransitions(dds::TopicWriter<msg::TransitionBatch>& writer, std::vector<msg::TransitionBatch>& ring,
                       uint64_t first, int64_t n, double rate_hz) {
  Rep rep;
  rep.first_key = first;
  rep.end_key = first + static_cast<uint64_t>(n);
  const SteadyClock::time_point start = SteadyClock::now();
  for (int64_t i = 0; i < n; ++i) {
    Pace(start, i, rate_hz);
    msg::TransitionBatch& batch = ring[static_cast<size_t>(i) % ring.size()];
    batch.sequence_number(first + static_cast<uint64_t>(i));
    for (;;) {
      batch.publish_time_ns(RealtimeNs());
      if (i == 0) rep.first_publish_ns = batch.publish_time_ns();
      const SteadyClock::time_point before = SteadyClock::now();
      if (writer.Write(batch).ok()) break;
      ++rep.backpressure_events;
      const int64_t blocked = std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now() - before).count();
      rep.backpressure_ns += blocked;
      rep.backpressure_max_ns = std::max(rep.backpressure_max_ns, blocked);
    }
  }
  if (!writer.WaitForAcknowledgments(std::chrono::seconds(10)))
    std::fprintf(stderr, "dds-transitions: not every batch acknowledged within 10 s\n");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return rep;
}

TransitionFigures TransitionRepFigures(const std::vector<Record>& records, const Rep& rep) {
  std::vector<double> latencies;
  uint64_t received = 0, transitions = 0;
  int64_t last_rx = rep.first_publish_ns;
  Collect(records, rep, &latencies, &received, &transitions, &last_rx);
  TransitionFigures f;
  f.p50_ms = Percentile(latencies, 0.50);
  f.p99_ms = Percentile(latencies, 0.99);
  const double seconds = 1e-9 * static_cast<double>(last_rx - rep.first_publish_ns);
  f.transitions_per_s = seconds > 0 ? static_cast<double>(transitions) / seconds : 0;
  f.lost = static_cast<double>(rep.end_key - rep.first_key) - static_cast<double>(received);
  f.backpressure = static_cast<double>(rep.backpressure_events);
  f.backpressure_ms = 1e-6 * static_cast<double>(rep.backpressure_ns);
  f.backpressure_max_ms = 1e-6 * static_cast<double>(rep.backpressure_max_ns);
  return f;
}

// Batches must arrive in sequence order with no gaps (reliable keep-all, one writer): count violations.
int64_t OrderViolations(const std::vector<Record>& records) {
  int64_t violations = 0;
  for (size_t i = 1; i < records.size(); ++i)
    if (records[i].key != records[i - 1].key + 1) ++violations;
  return violations;
}

}  // namespace

int RunDdsSubscriber(int argc, char** argv) {
  std::string topic, run_id, security;
  int64_t domain = 150;
  ArgParser parser("lcerl-bench dds-sub", "(internal) subscriber child of dds-weights / dds-transitions.");
  parser.AddString("topic", &topic, "weights or transitions");
  parser.AddString("run-id", &run_id, "run id to accept");
  parser.AddInt("domain", &domain, "DDS domain");
  parser.AddString("security", &security, "DDS Security root (reads as its monitor identity)");
  if (Status s = parser.Parse(argc, argv); !s.ok()) return UsageError("lcerl-bench dds-sub", s);
  (void)InitLogging("bench-sub", "warn");
  auto participant = MakeParticipant(domain, "bench-sub", security);
  if (!participant.ok()) {
    std::printf("error %s\n", participant.status().ToString().c_str());
    return 1;
  }
  if (topic == "weights")
    return Subscribe<msg::ActorWeights>(**participant, dds::TopicId::kWeights, run_id, &WeightsRecord);
  if (topic == "transitions")
    return Subscribe<msg::TransitionBatch>(**participant, dds::TopicId::kTransitions, run_id, &TransitionsRecord);
  std::printf("error unknown topic '%s'\n", topic.c_str());
  return 2;
}

int RunDdsWeightsBench(int argc, char** argv) {
  const char* program = "lcerl-bench dds-weights";
  CommonArgs common;
  int64_t subscribers = 1, samples = 300, warmup = 20;
  double rate_hz = 0;
  ArgParser parser(program,
                   "Walker2d actor (17-256-256-6, 71,942 floats) on lcerl/weights (reliable, transient-local, "
                   "keep-last 1) to N subscriber processes: p50/p99 latency and delivered rate, median of --reps.");
  parser.AddInt("subscribers", &subscribers, "subscriber processes");
  parser.AddDouble("rate", &rate_hz, "publications per second; 0 = unpaced (as fast as Write returns)");
  parser.AddInt("samples", &samples, "publications per repetition");
  parser.AddInt("warmup", &warmup, "publications before measuring (not counted)");
  common.AddTo(parser);
  if (auto exit_code = ParseCommandLine(parser, program, argc, argv)) return *exit_code;
  if (subscribers < 1 || samples < 1 || warmup < 0 || common.reps < 1 || rate_hz < 0)
    return UsageError(program, Status::InvalidArgument("subscribers, samples, reps >= 1; warmup, rate >= 0"));
  (void)InitLogging("bench", "warn");

  const std::string run_id = UniqueRunId("weights");
  auto participant = MakeParticipant(common.domain, "bench", common.security, "learner");
  if (!participant.ok()) return std::fprintf(stderr, "%s\n", participant.status().ToString().c_str()), 1;
  auto writer = dds::TopicWriter<msg::ActorWeights>::Create(**participant, dds::TopicId::kWeights);
  if (!writer.ok()) return std::fprintf(stderr, "%s\n", writer.status().ToString().c_str()), 1;

  std::vector<WeightsFigures> figures;
  int64_t backpressure = 0;
  {
    Subscribers subs;
    Status s = subs.Spawn(static_cast<int>(subscribers),
                          common.SubscriberArgs("weights", run_id));
    if (s.ok()) s = subs.WaitReady();
    if (s.ok() && !(*writer)->WaitForReaders(static_cast<int>(subscribers), std::chrono::seconds(20)))
      s = Status::Unavailable("not every subscriber matched within 20 s");
    if (!s.ok()) return std::fprintf(stderr, "%s: %s\n", program, s.ToString().c_str()), 1;

    msg::ActorWeights sample = dds::DemoActorWeights(run_id, 1);  // built once: we measure DDS, not the RNG
    PublishWeights(**writer, sample, 0, warmup, rate_hz);
    std::vector<Rep> reps;
    for (int64_t r = 0; r < common.reps; ++r)
      reps.push_back(PublishWeights(**writer, sample, static_cast<uint64_t>(warmup + r * samples), samples, rate_hz));
    auto per_child = subs.Finish();
    if (!per_child.ok()) return std::fprintf(stderr, "%s: %s\n", program, per_child.status().ToString().c_str()), 1;
    for (const Rep& rep : reps) {
      figures.push_back(WeightsRepFigures(*per_child, rep));
      backpressure += rep.backpressure_events;
    }
  }

  auto median_of = [&](double WeightsFigures::*field) {
    std::vector<double> v;
    for (const WeightsFigures& f : figures) v.push_back(f.*field);
    return Median(v);
  };
  const double bytes = 4.0 * static_cast<double>(dds::DemoActorWeights(run_id, 1).parameters().size());
  const double msgs_per_s = median_of(&WeightsFigures::msgs_per_s);
  if (common.json) {
    std::printf("{\"subscribers\": %lld, \"rate_hz\": %g, \"samples\": %lld, \"received\": %.6g, "
                "\"received_min\": %.6g, \"p50_ms\": %.4g, \"p99_ms\": %.4g, \"msgs_per_s\": %.6g, "
                "\"mb_per_s\": %.6g, \"payload_bytes\": %.0f, \"reps\": %lld, \"backpressure_events\": %lld, "
                "\"secured\": %s}\n",
                static_cast<long long>(subscribers), rate_hz, static_cast<long long>(samples),
                median_of(&WeightsFigures::received), median_of(&WeightsFigures::received_min),
                median_of(&WeightsFigures::p50_ms), median_of(&WeightsFigures::p99_ms), msgs_per_s,
                msgs_per_s * bytes / 1e6, bytes, static_cast<long long>(common.reps),
                static_cast<long long>(backpressure), common.security.empty() ? "false" : "true");
  } else {
    std::printf("weights (%.0f B) to %lld subscribers, %s: received %.1f of %lld per subscriber, p50 %.3f ms, "
                "p99 %.3f ms, %.1f msg/s per subscriber (%.1f MB/s), median of %lld\n",
                bytes, static_cast<long long>(subscribers),
                rate_hz > 0 ? (std::to_string(rate_hz) + " Hz").c_str() : "unpaced",
                median_of(&WeightsFigures::received), static_cast<long long>(samples),
                median_of(&WeightsFigures::p50_ms), median_of(&WeightsFigures::p99_ms), msgs_per_s,
                msgs_per_s * bytes / 1e6, static_cast<long long>(common.reps));
  }
  return 0;
}

int RunDdsTransitionsBench(int argc, char** argv) {
  const char* program = "lcerl-bench dds-transitions";
  CommonArgs common;
  int64_t batch = 64, transitions = 100000, warmup_batches = 100;
  double rate_hz = 0;
  ArgParser parser(program,
                   "Walker2d transitions (obs 17, act 6) in batches on lcerl/transitions (reliable, keep-all, bounded, "
                   "back-pressure) to one subscriber process: transitions/s and latency, median of --reps.");
  parser.AddInt("batch", &batch, "transitions per sample");
  parser.AddInt("transitions", &transitions, "transitions per repetition");
  parser.AddDouble("rate", &rate_hz, "batches per second; 0 = unpaced (back-pressure only)");
  parser.AddInt("warmup", &warmup_batches, "batches before measuring (not counted)");
  common.AddTo(parser);
  if (auto exit_code = ParseCommandLine(parser, program, argc, argv)) return *exit_code;
  if (batch < 1 || transitions < batch || warmup_batches < 0 || common.reps < 1 || rate_hz < 0)
    return UsageError(program, Status::InvalidArgument("batch >= 1, transitions >= batch, reps >= 1"));
  (void)InitLogging("bench", "warn");

  const std::string run_id = UniqueRunId("transitions");
  auto participant = MakeParticipant(common.domain, "bench", common.security, "worker");
  if (!participant.ok()) return std::fprintf(stderr, "%s\n", participant.status().ToString().c_str()), 1;
  auto writer = dds::TopicWriter<msg::TransitionBatch>::Create(**participant, dds::TopicId::kTransitions);
  if (!writer.ok()) return std::fprintf(stderr, "%s\n", writer.status().ToString().c_str()), 1;

  const int64_t batches = transitions / batch;
  std::vector<msg::TransitionBatch> ring;  // built once: we measure DDS, not the RNG
  for (uint64_t i = 0; i < 8; ++i) ring.push_back(dds::DemoTransitionBatch(run_id, i, static_cast<uint32_t>(batch)));

  std::vector<TransitionFigures> figures;
  int64_t order_violations = 0;
  {
    Subscribers subs;
    Status s = subs.Spawn(1, common.SubscriberArgs("transitions", run_id));
    if (s.ok()) s = subs.WaitReady();
    if (s.ok() && !(*writer)->WaitForReaders(1, std::chrono::seconds(20)))
      s = Status::Unavailable("the subscriber did not match within 20 s");
    if (!s.ok()) return std::fprintf(stderr, "%s: %s\n", program, s.ToString().c_str()), 1;

    PublishTransitions(**writer, ring, 0, warmup_batches, rate_hz);
    std::vector<Rep> reps;
    for (int64_t r = 0; r < common.reps; ++r)
      reps.push_back(
          PublishTransitions(**writer, ring, static_cast<uint64_t>(warmup_batches + r * batches), batches, rate_hz));
    auto per_child = subs.Finish();
    if (!per_child.ok()) return std::fprintf(stderr, "%s: %s\n", program, per_child.status().ToString().c_str()), 1;
    order_violations = OrderViolations((*per_child)[0]);
    for (const Rep& rep : reps) figures.push_back(TransitionRepFigures((*per_child)[0], rep));
  }

  auto median_of = [&](double TransitionFigures::*field) {
    std::vector<double> v;
    for (const TransitionFigures& f : figures) v.push_back(f.*field);
    return Median(v);
  };
  const double bytes = static_cast<double>(batch) * (2 * 17 + 6 + 1) * 4 + 2.0 * static_cast<double>(batch);
  if (common.json) {
    std::printf("{\"batch\": %lld, \"transitions\": %lld, \"rate_hz\": %g, \"transitions_per_s\": %.6g, "
                "\"p50_ms\": %.4g, \"p99_ms\": %.4g, \"backpressure_events\": %.6g, \"backpressure_ms\": %.4g, \"backpressure_max_ms\": %.4g, \"lost\": %.6g, "
                "\"order_violations\": %lld, \"sample_payload_bytes\": %.0f, \"reps\": %lld, \"secured\": %s}\n",
                static_cast<long long>(batch), static_cast<long long>(batches * batch), rate_hz,
                median_of(&TransitionFigures::transitions_per_s), median_of(&TransitionFigures::p50_ms),
                median_of(&TransitionFigures::p99_ms), median_of(&TransitionFigures::backpressure),
                median_of(&TransitionFigures::backpressure_ms), median_of(&TransitionFigures::backpressure_max_ms),
                median_of(&TransitionFigures::lost),
                static_cast<long long>(order_violations), bytes,
                static_cast<long long>(common.reps), common.security.empty() ? "false" : "true");
  } else {
    std::printf("transitions, batch %lld (%.0f B/sample): %.0f transitions/s, p50 %.3f ms, p99 %.3f ms, "
                "%.0f back-pressure events, %.0f lost, %lld out of order, median of %lld\n",
                static_cast<long long>(batch), bytes, median_of(&TransitionFigures::transitions_per_s),
                median_of(&TransitionFigures::p50_ms), median_of(&TransitionFigures::p99_ms),
                median_of(&TransitionFigures::backpressure), median_of(&TransitionFigures::lost),
                static_cast<long long>(order_violations), static_cast<long long>(common.reps));
  }
  return 0;
}

}  // namespace lcerl::bench
