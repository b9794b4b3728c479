#include "deploy/cli/security_command.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "common/dds/security_identity.h"
#include "common/dds/security_setup.h"
#include "common/util/args.h"

namespace lcerl {
namespace {

constexpr const char* kUsage =
    "usage: lcerl security init DIR [--roles learner,coordinator,worker,operator,monitor] [--days N]\n"
    "       lcerl security add-worker DIR NAME [--role worker] [--days N]\n"
    "       lcerl security check DIR [--identity NAME]\n"
    "DDS Security for lcerl runs: a CA, signed governance and permissions, one identity per role (docs/security.md).\n";

Status CheckDays(int64_t days) {
  return days >= 1 && days <= 36500 ? Status::OK() : Status::InvalidArgument("--days must be in [1, 36500]");
}

StatusOr<std::vector<dds::SecurityRole>> ParseRoles(const std::string& list) {
  std::vector<dds::SecurityRole> roles;
  size_t from = 0;
  while (from <= list.size()) {
    const size_t comma = std::min(list.find(',', from), list.size());
    auto role = dds::ParseSecurityRole(list.substr(from, comma - from));
    if (!role.ok()) return Status::InvalidArgument("--roles: " + role.status().message());
    roles.push_back(*role);
    from = comma + 1;
  }
  return roles;
}

int Init(int argc, char** argv) {
  const std::string program = "lcerl security init";
  std::string dir, roles_text = "learner,coordinator,worker,operator,monitor";
  int64_t days = 365;
  ArgParser p(program, "Makes DIR: a CA, the governance and one identity per role, all signed by the CA.");
  p.AddPositional("dir", &dir, "directory to make (must not hold a CA yet)");
  p.AddString("roles", &roles_text, "identities to make, one per role, named by it");
  p.AddInt("days", &days, "validity of the CA, certificates and permissions", CheckDays);
  if (auto code = ParseCommandLine(p, program, argc, argv, 3)) return *code;
  auto roles = ParseRoles(roles_text);
  if (!roles.ok()) return UsageError(program, roles.status());
  dds::SecurityValidity validity;
  validity.valid_seconds = days * 86400;
  if (Status s = dds::InitSecurityDir(dir, *roles, validity); !s.ok())
    return std::fprintf(stderr, "%s: %s\n", program.c_str(), s.message().c_str()), 1;
  std::printf("%s: CA, governance and identities %s, valid %lld days; keep %s/ca.key private\n", dir.c_str(),
              roles_text.c_str(), static_cast<long long>(days), dir.c_str());
  return 0;
}

int AddWorker(int argc, char** argv) {
  const std::string program = "lcerl security add-worker";
  std::string dir, name, role_text = "worker";
  int64_t days = 365;
  ArgParser p(program, "Adds identity NAME to DIR, signed by its CA; copy DIR/NAME to the host that uses it.");
  p.AddPositional("dir", &dir, "a directory `lcerl security init` made (it holds ca.key)");
  p.AddPositional("name", &name, "the new identity's name, e.g. the worker host's");
  p.AddString("role", &role_text, "its permissions: learner, coordinator, worker, operator or monitor");
  p.AddInt("days", &days, "validity of its certificate and permissions", CheckDays);
  if (auto code = ParseCommandLine(p, program, argc, argv, 3)) return *code;
  auto role = dds::ParseSecurityRole(role_text);
  if (!role.ok()) return UsageError(program, role.status());
  dds::SecurityValidity validity;
  validity.valid_seconds = days * 86400;
  if (Status s = dds::AddSecurityIdentity(dir, name, *role, validity); !s.ok())
    return std::fprintf(stderr, "%s: %s\n", program.c_str(), s.message().c_str()), 1;
  std::printf("%s/%s: %s identity, valid %lld days; on its host: --security <copy of %s/%s>\n", dir.c_str(),
              name.c_str(), role_text.c_str(), static_cast<long long>(days), dir.c_str(), name.c_str());
  return 0;
}

int Check(int argc, char** argv) {
  const std::string program = "lcerl security check";
  std::string dir, identity = "worker";
  ArgParser p(program, "Checks one identity's files as every lcerl process does before it joins a domain.");
  p.AddPositional("dir", &dir, "a security root, or one identity's directory");
  p.AddString("identity", &identity, "the identity in a security root");
  if (auto code = ParseCommandLine(p, program, argc, argv, 3)) return *code;
  auto loaded = dds::LoadSecurityIdentity(dir, identity);
  if (!loaded.ok()) return std::fprintf(stderr, "%s: %s\n", program.c_str(), loaded.status().message().c_str()), 1;
  std::printf("%s: %s, certificate and permissions valid, signed by %s\n", loaded->dir.c_str(),
              loaded->subject.c_str(), loaded->ca.c_str());
  return 0;
}

}  // namespace

int RunSecurityCommand(int argc, char** argv) {
  const std::string sub = argc >= 3 ? argv[2] : "";
  if (sub == "init") return Init(argc, argv);
  if (sub == "add-worker") return AddWorker(argc, argv);
  if (sub == "check") return Check(argc, argv);
  if (sub == "--help" || sub == "-h") return std::printf("%s", kUsage), 0;
  std::fprintf(stderr, "lcerl security: %s\n%s",
               sub.empty() ? "a subcommand is needed" : ("unknown subcommand '" + sub + "'").c_str(), kUsage);
  return 2;
}

}  // namespace lcerl
