// RoleProcess: what every role executable (lcerl-learner, lcerl-worker, lcerl-coordinator) does around its own
// work: the common flags (--domain, --discovery-server, --log-level) and --config/--set/--task, logging with the
// role in every line, one participant on the run's domain, lcerl/control followed (STOP ends the process,
// PAUSE/RESUME toggle paused(), CHECKPOINT is counted for the role to act on; each command, by issuer and
// command_id, is applied once: command_ledger.h), SIGINT/SIGTERM as STOP.
// Thread safety: the flags may be read from any thread; one RoleProcess per process.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "common/config/lcerl_config.pb.h"
#include "common/dds/command_ledger.h"
#include "common/dds/participant.h"
#include "common/dds/typed_topic.h"
#include "common/util/args.h"

namespace lcerl::dds {

class RoleProcess {
 public:
  // Parses argv and joins the domain. On failure returns nullptr and sets *exit_code (2 bad usage or config,
  // 1 runtime failure); on --help prints it and sets *exit_code = 0. add_role_flags adds a role's own flags.
  static std::unique_ptr<RoleProcess> Start(const std::string& role, const std::string& summary, int argc,
                                            char** argv, int* exit_code,
                                            const std::function<void(ArgParser&)>& add_role_flags = nullptr);
  ~RoleProcess();

  const config::RunConfig& config() const { return config_; }
  const std::string& run_id() const { return run_id_; }
  const std::string& process_id() const { return process_id_; }
  // DDS Security's directory (--security or dds.security_dir); empty: unsecured.
  const std::string& security_dir() const { return security_dir_; }
  // For a warning about a peer that never matched: under DDS Security, where to look ("" when unsecured).
  std::string UnmatchedPeerHint() const;
  Participant& participant() { return *participant_; }
  // Leaves the domain and joins it again with a new participant (a new GUID: discovery starts afresh with every
  // peer), for a role that lacked a peer too long (service.rejoin_seconds). The caller destroys every reader and
  // writer it made from participant() before, and makes them again after; lcerl/control is made again here, and
  // the commands already applied stay applied. Call it from one thread, with no DDS callback of the caller's
  // running. Test hook: with LCERL_TEST_FIRST_JOIN_DOMAIN=D the process's first participant joins domain D
  // instead, where it finds no peer of its run, and a Rejoin() joins the run's own.
  Status Rejoin();
  int rejoins() const { return rejoins_; }

  bool stop_requested() const { return stop_.load(); }
  // The role ends itself as on STOP (e.g. a worker that found no coordinator of its run for too long).
  void RequestStop() { stop_ = true; }
  bool paused() const { return paused_.load(); }
  uint64_t checkpoint_requests() const { return checkpoint_requests_.load(); }
  // Sleeps up to d, returning early (false) once a stop was requested.
  bool SleepFor(std::chrono::milliseconds d) const;

 private:
  RoleProcess() = default;
  // Creates the participant and the lcerl/control reader on it.
  Status Join(const ParticipantOptions& options);
  config::RunConfig config_;
  std::string run_id_, process_id_, security_dir_;
  ParticipantOptions options_;
  int rejoins_ = 0;
  std::unique_ptr<Participant> participant_;
  std::unique_ptr<TopicReader<msg::RunControl>> control_;
  CommandLedger applied_controls_;  // the RunControl commands applied; the reader's thread only
  std::atomic<bool> paused_{false};
  std::atomic<uint64_t> checkpoint_requests_{0};
  static std::atomic<bool> stop_;
};

}  // namespace lcerl::dds
