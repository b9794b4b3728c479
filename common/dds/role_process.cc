#include "common/dds/role_process.h"

#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdio>
#include <thread>

#include "common/config/config_flags.h"
#include "common/dds/vocabulary.h"
#include "common/util/log.h"
#include "common/util/test_hooks.h"

namespace lcerl::dds {

std::atomic<bool> RoleProcess::stop_{false};

std::unique_ptr<RoleProcess> RoleProcess::Start(const std::string& role, const std::string& summary, int argc,
                                                char** argv, int* exit_code,
                                                const std::function<void(ArgParser&)>& add_role_flags) {
  const std::string program = "lcerl-" + role;
  CommonFlags common;
  config::ConfigFlags config_flags;
  ArgParser parser(program, summary);
  config_flags.AddTo(parser);
  AddCommonFlags(parser, &common);
  if (add_role_flags) add_role_flags(parser);
  if (auto code = ParseCommandLine(parser, program, argc, argv)) return *exit_code = *code, nullptr;
  auto config = config_flags.Load();
  if (!config.ok()) return *exit_code = UsageError(program, config.status()), nullptr;
  if (Status s = InitLogging(role, common.log_level); !s.ok()) return *exit_code = UsageError(program, s), nullptr;

  std::unique_ptr<RoleProcess> self(new RoleProcess());
  self->config_ = *config;
  self->run_id_ = config::EffectiveRunId(self->config_);
  self->process_id_ = DefaultProcessId();
  ParticipantOptions options =
      OptionsFromConfig(self->config_.dds(), role, static_cast<int>(common.domain), common.discovery_server,
                        common.security);
  options.process_id = self->process_id_;
  self->security_dir_ = options.security_dir;
  self->options_ = options;
  ParticipantOptions first = options;
  if (const int64_t domain = TestHookStep("LCERL_TEST_FIRST_JOIN_DOMAIN"); domain >= 0) {
    first.domain = static_cast<int>(domain);
    spdlog::warn("test hook: the first participant joins domain {}, not the run's {}", first.domain, options.domain);
  }
  if (Status s = self->Join(first); !s.ok()) return spdlog::error("{}", s.message()), *exit_code = 1, nullptr;
  std::signal(SIGINT, [](int) { stop_ = true; });
  std::signal(SIGTERM, [](int) { stop_ = true; });
  spdlog::info("joined run {} on domain {} ({}{})", self->run_id_, first.domain,
               options.discovery_server.empty() ? "multicast discovery" : "discovery server " + options.discovery_server,
               options.security_dir.empty() ? "" : "; DDS Security from " + options.security_dir);
  return self;
}

Status RoleProcess::Join(const ParticipantOptions& options) {
  auto participant = Participant::Create(options);
  if (!participant.ok()) return participant.status();
  participant_ = std::move(*participant);
  auto control = TopicReader<msg::RunControl>::Create(
      *participant_, TopicId::kControl, run_id_, [this](const msg::RunControl& m) {
        // An issuer writes a command again when a new reader matches (lcerl-topics control): apply it once.
        if (!applied_controls_.FirstTime(m.issuer(), m.command_id())) return;
        spdlog::info("run control {} from {}", m.command(), m.issuer());
        if (m.command() == control::kStop) stop_ = true;
        else if (m.command() == control::kPause) paused_ = true;
        else if (m.command() == control::kResume) paused_ = false;
        else if (m.command() == control::kCheckpoint) ++checkpoint_requests_;
      });
  if (!control.ok()) return control.status();
  control_ = std::move(*control);
  return Status::OK();
}

Status RoleProcess::Rejoin() {
  control_.reset();  // before the participant it belongs to
  participant_.reset();
  ++rejoins_;
  return Join(options_);
}

RoleProcess::~RoleProcess() {
  control_.reset();  // before the participant it belongs to
  participant_.reset();
}

std::string RoleProcess::UnmatchedPeerHint() const {
  if (security_dir_.empty()) return "";
  return " (under DDS Security a peer whose identity or permissions are refused never matches: `lcerl security "
         "check " + security_dir_ + "`)";
}

bool RoleProcess::SleepFor(std::chrono::milliseconds d) const {
  const auto until = std::chrono::steady_clock::now() + d;
  while (!stop_ && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return !stop_;
}

}  // namespace lcerl::dds
