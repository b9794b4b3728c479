// lcerl-env rollout, run as a user runs it: the rows' reward terms are the task's own and add up to the reward.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "tests/support/paths.h"
#include "tests/support/subprocess.h"

namespace lcerl {
namespace {

using namespace std::chrono_literals;
using testing::BinPath;
using testing::Subprocess;

std::vector<std::string> Lines(std::vector<std::string> args) {
  args.insert(args.begin(), BinPath("lcerl-env"));
  Subprocess tool(std::move(args));
  EXPECT_TRUE(tool.started());
  std::vector<std::string> lines;
  while (auto line = tool.ReadLine(30s)) lines.push_back(*line);
  EXPECT_EQ(tool.Wait(), 0);
  return lines;
}

// The number after "key": in a JSON line (NaN if absent).
double Member(const std::string& line, const std::string& key) {
  const size_t at = line.find("\"" + key + "\":");
  if (at == std::string::npos) return NAN;
  return std::strtod(line.c_str() + at + key.size() + 3, nullptr);
}

TEST(EnvCliTest, MemgRolloutShowsCostCarbonAndUnmetEnergyAsItsRewardTerms) {
  const std::vector<std::string> rows =
      Lines({"rollout", "--task", "MEMG-v0", "--seed", "3", "--policy", "random"});
  ASSERT_EQ(rows.size(), 25u) << "the reset row and 24 hours";
  for (size_t i = 1; i < rows.size(); ++i) {
    const std::string& row = rows[i];
    const size_t terms = row.find("\"reward_terms\":{");
    ASSERT_NE(terms, std::string::npos) << row;
    const std::string object = row.substr(terms, row.find('}', terms) - terms);
    EXPECT_EQ(object.find("forward"), std::string::npos) << "no locomotion terms: " << object;
    const double cost = Member(object, "cost"), carbon = Member(object, "carbon"), unmet = Member(object, "unmet");
    ASSERT_TRUE(std::isfinite(cost) && std::isfinite(carbon) && std::isfinite(unmet)) << object;
    EXPECT_GT(carbon, 0) << "every hour burns gas or imports: " << row;
    EXPECT_GE(unmet, 0);
    EXPECT_NEAR(Member(row, "reward"), -(cost + carbon + unmet), 1e-12) << row;
    EXPECT_NE(row.find("\"x_position\":null"), std::string::npos) << "MEMG-v0 has no body: " << row;
  }
  const std::vector<std::string> csv =
      Lines({"rollout", "--task", "MEMG-v0", "--seed", "3", "--steps", "2", "--format", "csv"});
  ASSERT_GE(csv.size(), 2u);
  EXPECT_EQ(csv[0].rfind("step,reward,reward_cost,reward_carbon,reward_unmet,terminated,truncated,", 0), 0u)
      << csv[0];
}

TEST(EnvCliTest, LocomotionRolloutKeepsItsFourTermsThatAddUpToTheReward) {
  const std::vector<std::string> rows =
      Lines({"rollout", "--task", "Hopper-v4", "--seed", "1", "--steps", "20", "--policy", "random"});
  ASSERT_GE(rows.size(), 21u);
  for (size_t i = 1; i < rows.size(); ++i) {
    const std::string& row = rows[i];
    if (Member(row, "step") == 0) continue;  // a reset row after an episode's end
    const double forward = Member(row, "forward"), control = Member(row, "control"),
                 contact = Member(row, "contact"), healthy = Member(row, "healthy");
    EXPECT_NEAR(Member(row, "reward"), forward - control - contact + healthy, 1e-12) << row;
    EXPECT_TRUE(std::isfinite(Member(row, "x_position"))) << row;
  }
}

}  // namespace
}  // namespace lcerl
