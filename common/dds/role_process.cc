#include "common/dds/role_process.h"

#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdio>
#include <thread>

#include "common/config/config_flags.h"
#include "common/dds/vocabulary.h"
#include "common/util/log.h"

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
  auto participant = Participant::Create(options);
  if (!participant.ok()) return spdlog::error("{}", participant.status().message()), *exit_code = 1, nullptr;
  self->participant_ = std::move(*participant);

  RoleProcess* raw = self.get();
  auto control = TopicReader<msg::RunControl>::Create(
      *self->participant_, TopicId::kControl, self->run_id_, [raw](const msg::RunControl& m) {
        // An issuer writes a command again when a new reader matches (lcerl-topics control): apply it once.
        if (!raw->applied_controls_.FirstTime(m.issuer(), m.command_id())) return;
        spdlog::info("run control {} from {}", m.command(), m.issuer());
        if (m.command() == control::kStop) stop_ = true;
        else if (m.command() == control::kPause) raw->paused_ = true;
        else if (m.command() == control::kResume) raw->paused_ = false;
        else if (m.command() == control::kCheckpoint) ++raw->checkpoint_requests_;
      });
  if (!control.ok()) return spdlog::error("{}", control.status().message()), *exit_code = 1, nullptr;
  self->control_ = std::move(*control);
  std::signal(SIGINT, [](int) { stop_ = true; });
  std::signal(SIGTERM, [](int) { stop_ = true; });
  spdlog::info("joined run {} on domain {} ({}{})", self->run_id_, options.domain,
               options.discovery_server.empty() ? "multicast discovery" : "discovery server " + options.discovery_server,
               options.security_dir.empty() ? "" : "; DDS Security from " + options.security_dir);
  return self;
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
