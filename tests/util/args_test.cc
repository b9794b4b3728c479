#include "common/util/args.h"

#include <gtest/gtest.h>

#include <vector>

namespace lcerl {
namespace {

Status ParseVec(ArgParser& p, std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return p.Parse(static_cast<int>(argv.size()), argv.data(), 0);
}

TEST(ArgParserTest, ParsesFlagsPositionalsAndRepeats) {
  ArgParser p("prog", "test");
  std::string topic, config;
  int64_t steps = 5;
  bool json = false;
  std::vector<std::string> sets;
  p.AddPositional("TOPIC", &topic, "a topic");
  p.AddString("config", &config, "config file");
  p.AddInt("steps", &steps, "steps");
  p.AddBool("json", &json, "json");
  p.AddRepeated("set", &sets, "override");
  ASSERT_TRUE(ParseVec(p, {"lcerl/weights", "--config=a.pbtxt", "--steps", "12", "--json", "--set", "x=1",
                           "--set", "y=2"})
                  .ok());
  EXPECT_EQ(topic, "lcerl/weights");
  EXPECT_EQ(config, "a.pbtxt");
  EXPECT_EQ(steps, 12);
  EXPECT_TRUE(json);
  EXPECT_EQ(sets, (std::vector<std::string>{"x=1", "y=2"}));
}

TEST(ArgParserTest, ErrorsNameTheFlag) {
  ArgParser p("prog", "test");
  int64_t steps = 0;
  p.AddInt("steps", &steps, "steps");
  Status s = ParseVec(p, {"--steps", "abc"});
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--steps"), std::string::npos);
  Status unknown = ParseVec(p, {"--nope"});
  EXPECT_NE(unknown.message().find("--nope"), std::string::npos);
  Status missing = ParseVec(p, {"--steps"});
  EXPECT_NE(missing.message().find("needs a value"), std::string::npos);
}

TEST(ArgParserTest, MissingRequiredPositionalAndHelp) {
  ArgParser p("prog", "test");
  std::string topic;
  p.AddPositional("TOPIC", &topic, "a topic");
  EXPECT_FALSE(ParseVec(p, {}).ok());
  ASSERT_TRUE(ParseVec(p, {"--help"}).ok());
  EXPECT_TRUE(p.help_requested());
  EXPECT_NE(p.Help().find("TOPIC"), std::string::npos);
}

TEST(ArgParserTest, HelpStatesEachDefaultOnce) {
  ArgParser p("prog", "test");
  int64_t jobs = 2, seconds = 10;
  p.AddInt("jobs", &jobs, "runs at once (default: the CPU count)");
  p.AddInt("seconds", &seconds, "between lines");
  const std::string help = p.Help();
  EXPECT_NE(help.find("runs at once (default: the CPU count)\n"), std::string::npos) << help;
  EXPECT_NE(help.find("between lines (default: 10)\n"), std::string::npos) << help;
}

}  // namespace
}  // namespace lcerl

namespace lcerl {
namespace {

TEST(ParseCommandLineTest, EndsOnHelpAndOnBadUsageGoesOnOtherwise) {
  auto run = [](std::vector<std::string> args) {
    ArgParser p("prog", "test");
    int64_t steps = 0;
    p.AddInt("steps", &steps, "steps");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    return ParseCommandLine(p, "prog", static_cast<int>(argv.size()), argv.data(), 0);
  };
  EXPECT_EQ(run({"--steps", "3"}), std::nullopt);
  EXPECT_EQ(run({"--help"}), 0);
  EXPECT_EQ(run({"--steps", "x"}), 2);
  EXPECT_EQ(run({"--nope"}), 2);
}

TEST(ArgParserTest, ChecksSeeEveryValueAndTheirErrorsAreUsageErrors) {
  ArgParser p("prog", "test");
  int64_t even = 0;
  std::string word;
  p.AddInt("even", &even, "an even number",
           [](int64_t v) { return v % 2 == 0 ? Status::OK() : Status::InvalidArgument("--even: odd"); });
  p.AddString("word", &word, "no spaces", [](const std::string& v) {
    return v.find(' ') == std::string::npos ? Status::OK() : Status::InvalidArgument("--word: has a space");
  });
  EXPECT_TRUE(ParseVec(p, {"--even", "4", "--word", "ok"}).ok());
  EXPECT_EQ(even, 4);
  EXPECT_EQ(word, "ok");
  EXPECT_EQ(ParseVec(p, {"--even", "3"}).message(), "--even: odd");
  EXPECT_EQ(even, 4);  // a refused value is not stored
  EXPECT_EQ(ParseVec(p, {"--word", "a b"}).message(), "--word: has a space");
}

TEST(CommonFlagsTest, DomainAndDiscoveryServerAreCheckedWhenParsed) {
  auto parse = [](std::vector<std::string> args, CommonFlags* flags) {
    ArgParser p("prog", "test");
    AddCommonFlags(p, flags);
    return ParseVec(p, std::move(args));
  };
  CommonFlags flags;
  ASSERT_TRUE(parse({"--domain", "232", "--discovery-server", "10.0.0.1:11811"}, &flags).ok());
  EXPECT_EQ(flags.domain, 232);
  EXPECT_EQ(flags.discovery_server, "10.0.0.1:11811");
  EXPECT_TRUE(parse({"--domain", "0", "--discovery-server", ""}, &flags).ok());  // empty: multicast
  for (const char* domain : {"999", "233", "-1"}) {
    Status s = parse({"--domain", domain}, &flags);
    EXPECT_FALSE(s.ok()) << domain;
    EXPECT_NE(s.message().find("--domain"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("0 to 232"), std::string::npos) << s.message();
  }
  for (const char* server : {"garbage", "host:", ":11811", "host:0", "host:70000", "host:12x"}) {
    Status s = parse({"--discovery-server", server}, &flags);
    EXPECT_FALSE(s.ok()) << server;
    EXPECT_NE(s.message().find("HOST:PORT"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find(server), std::string::npos) << s.message();
  }
}

}  // namespace
}  // namespace lcerl
