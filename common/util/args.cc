#include "common/util/args.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "common/util/dds_address.h"

namespace lcerl {

ArgParser::ArgParser(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

void ArgParser::AddString(const std::string& name, std::string* out, const std::string& help,
                          std::function<Status(const std::string&)> check) {
  flags_.push_back({name, help, true, *out, [out, check](const std::string& v) {
                      if (check)
                        if (Status s = check(v); !s.ok()) return s;
                      *out = v;
                      return Status::OK();
                    }});
}

void ArgParser::AddInt(const std::string& name, int64_t* out, const std::string& help,
                       std::function<Status(int64_t)> check) {
  flags_.push_back({name, help, true, std::to_string(*out), [out, name, check](const std::string& v) {
                      char* end = nullptr;
                      errno = 0;
                      long long parsed = std::strtoll(v.c_str(), &end, 10);
                      if (v.empty() || *end != '\0' || errno != 0)
                        return Status::InvalidArgument("--" + name + ": '" + v + "' is not an integer");
                      if (check)
                        if (Status s = check(parsed); !s.ok()) return s;
                      *out = parsed;
                      return Status::OK();
                    }});
}

void ArgParser::AddDouble(const std::string& name, double* out, const std::string& help) {
  std::ostringstream def;
  def << *out;
  flags_.push_back({name, help, true, def.str(), [out, name](const std::string& v) {
                      char* end = nullptr;
                      double parsed = std::strtod(v.c_str(), &end);
                      if (v.empty() || *end != '\0')
                        return Status::InvalidArgument("--" + name + ": '" + v + "' is not a number");
                      *out = parsed;
                      return Status::OK();
                    }});
}

void ArgParser::AddBool(const std::string& name, bool* out, const std::string& help) {
  flags_.push_back({name, help, false, "", [out](const std::string&) {
                      *out = true;
                      return Status::OK();
                    }});
}

void ArgParser::AddRepeated(const std::string& name, std::vector<std::string>* out, const std::string& help) {
  flags_.push_back({name, help + " (repeatable)", true, "", [out](const std::string& v) {
                      out->push_back(v);
                      return Status::OK();
                    }});
}

void ArgParser::AddPositional(const std::string& name, std::string* out, const std::string& help, bool required) {
  positionals_.push_back({name, help, required, out});
}

ArgParser::Flag* ArgParser::Find(const std::string& name) {
  for (Flag& f : flags_)
    if (f.name == name) return &f;
  return nullptr;
}

Status ArgParser::Parse(int argc, char** argv, int first) {
  size_t next_positional = 0;
  for (int i = first; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      help_requested_ = true;
      return Status::OK();
    }
    if (arg.rfind("--", 0) == 0) {
      std::string name = arg.substr(2);
      std::string value;
      bool has_inline_value = false;
      if (size_t eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        has_inline_value = true;
      }
      Flag* flag = Find(name);
      if (flag == nullptr) return Status::InvalidArgument("unknown flag --" + name);
      if (flag->takes_value && !has_inline_value) {
        if (i + 1 >= argc) return Status::InvalidArgument("--" + name + " needs a value");
        value = argv[++i];
      } else if (!flag->takes_value && has_inline_value) {
        return Status::InvalidArgument("--" + name + " takes no value");
      }
      if (Status s = flag->set(value); !s.ok()) return s;
      continue;
    }
    if (next_positional >= positionals_.size())
      return Status::InvalidArgument("unexpected argument '" + arg + "'");
    *positionals_[next_positional++].out = arg;
  }
  for (size_t p = next_positional; p < positionals_.size(); ++p)
    if (positionals_[p].required) return Status::InvalidArgument("missing argument " + positionals_[p].name);
  return Status::OK();
}

std::string ArgParser::Help() const {
  std::ostringstream out;
  out << "usage: " << program_;
  for (const Positional& p : positionals_) out << (p.required ? " " : " [") << p.name << (p.required ? "" : "]");
  if (!flags_.empty()) out << " [flags]";
  out << "\n\n" << summary_ << "\n";
  if (!positionals_.empty()) {
    out << "\narguments:\n";
    for (const Positional& p : positionals_) out << "  " << p.name << "\n      " << p.help << "\n";
  }
  out << "\nflags:\n";
  for (const Flag& f : flags_) {
    out << "  --" << f.name << (f.takes_value ? " VALUE" : "") << "\n      " << f.help;
    // A help text that says its default in its own words ("default: the CPU count") is not told it twice.
    if (f.takes_value && !f.default_text.empty() && f.help.find("(default") == std::string::npos)
      out << " (default: " << f.default_text << ")";
    out << "\n";
  }
  out << "  --help\n      show this text\n";
  return out.str();
}

void AddCommonFlags(ArgParser& parser, CommonFlags* flags) {
  parser.AddInt("domain", &flags->domain, "DDS domain id (default: dds.domain of the config, 42)",
                [](int64_t domain) {
                  return IsDdsDomain(domain) ? Status::OK()
                                             : Status::InvalidArgument("--domain: " + std::to_string(domain) +
                                                                       " is not a DDS domain id (0 to " +
                                                                       std::to_string(kMaxDdsDomain) + ")");
                });
  parser.AddString("discovery-server", &flags->discovery_server,
                   "HOST:PORT of a Fast DDS Discovery Server (default: multicast discovery)",
                   [](const std::string& server) {
                     // Empty is the default (multicast), as a systemd unit's empty ${LCERL_DISCOVERY_SERVER} gives.
                     return server.empty() || IsHostPort(server) ? Status::OK()
                                               : Status::InvalidArgument("--discovery-server: expected HOST:PORT, got '" +
                                                                         server + "'");
                   });
  parser.AddString("security", &flags->security,
                   "DDS Security: the directory `lcerl security init` made, or one identity's directory in it "
                   "(default: dds.security_dir of the config; empty = unsecured)");
  parser.AddString("log-level", &flags->log_level, "trace|debug|info|warn|error");
}

std::optional<int> ParseCommandLine(ArgParser& parser, const std::string& program, int argc, char** argv,
                                    int first) {
  if (Status s = parser.Parse(argc, argv, first); !s.ok()) return UsageError(program, s);
  if (parser.help_requested()) {
    std::fputs(parser.Help().c_str(), stdout);
    return 0;
  }
  return std::nullopt;
}

int UsageError(const std::string& program, const Status& status) {
  std::fprintf(stderr, "%s: %s\n(see %s --help)\n", program.c_str(), status.message().c_str(), program.c_str());
  return 2;
}

}  // namespace lcerl
