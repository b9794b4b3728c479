// ArgParser: the command-line conventions shared by every lcerl command (see docs/cli.md):
//   --flag VALUE or --flag=VALUE, presence flags (--json), repeatable flags (--set a=b --set c=d),
//   positional arguments in order, and --help text generated from the declarations.
// Parse() returns InvalidArgument naming the offending flag; callers exit 2 on it (UsageError helps).
// Not thread-safe; meant for main().
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/util/status.h"

namespace lcerl {

class ArgParser {
 public:
  ArgParser(std::string program, std::string summary);

  // A check, when given, sees each parsed value; its error is the flag's usage error (exit 2).
  void AddString(const std::string& name, std::string* out, const std::string& help,
                 std::function<Status(const std::string&)> check = nullptr);
  void AddInt(const std::string& name, int64_t* out, const std::string& help,
              std::function<Status(int64_t)> check = nullptr);
  void AddDouble(const std::string& name, double* out, const std::string& help);
  void AddBool(const std::string& name, bool* out, const std::string& help);  // presence sets true
  void AddRepeated(const std::string& name, std::vector<std::string>* out, const std::string& help);
  // Positional arguments are filled in declaration order; missing required ones are an error.
  void AddPositional(const std::string& name, std::string* out, const std::string& help, bool required = true);

  // Parses argv[first..argc). On --help sets help_requested() and returns OK without checking required args.
  Status Parse(int argc, char** argv, int first = 1);
  bool help_requested() const { return help_requested_; }
  std::string Help() const;

 private:
  struct Flag {
    std::string name;
    std::string help;
    bool takes_value = true;
    std::string default_text;
    std::function<Status(const std::string&)> set;
  };
  struct Positional {
    std::string name;
    std::string help;
    bool required;
    std::string* out;
  };
  Flag* Find(const std::string& name);

  std::string program_;
  std::string summary_;
  std::vector<Flag> flags_;
  std::vector<Positional> positionals_;
  bool help_requested_ = false;
};

// Flags every lcerl process accepts. domain < 0 means "take it from the config" (dds.domain).
struct CommonFlags {
  int64_t domain = -1;
  std::string discovery_server;  // HOST:PORT of a Fast DDS Discovery Server; empty = multicast discovery
  std::string log_level = "info";
  std::string security;          // DDS Security directory (`lcerl security init`); empty: dds.security_dir
};
void AddCommonFlags(ArgParser& parser, CommonFlags* flags);

// Prints "<program>: <message>\n(see --help)" to stderr and returns 2, the exit code for bad usage.
int UsageError(const std::string& program, const Status& status);

// The start of every command: parses argv[first..argc) and returns the exit code when the command ends here
// (0 after printing --help to stdout, 2 after a usage error on stderr), or nullopt to go on.
std::optional<int> ParseCommandLine(ArgParser& parser, const std::string& program, int argc, char** argv,
                                    int first = 1);

}  // namespace lcerl
