// The run records (common/io/run_records.h): what the writers write, the readers read back exactly.
#include "common/io/run_records.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lcerl::io {
namespace {

CurveRow Row(int64_t counted, double rl, bool archive, double best) {
  CurveRow r;
  r.counted_steps = counted;
  r.total_env_steps = counted * 2 + 1;
  r.wall_seconds = counted / 7.0;
  r.rl_return_mean = rl;
  r.rl_return_std = rl / 3;
  r.has_best_archive = archive;
  r.best_archive_return_mean = archive ? best : 0;
  r.best_archive_return_std = archive ? best / 9 : 0;
  return r;
}

void ExpectSameRow(const CurveRow& a, const CurveRow& b) {
  EXPECT_EQ(a.counted_steps, b.counted_steps);
  EXPECT_EQ(a.total_env_steps, b.total_env_steps);
  EXPECT_EQ(a.wall_seconds, b.wall_seconds);
  EXPECT_EQ(a.rl_return_mean, b.rl_return_mean);
  EXPECT_EQ(a.rl_return_std, b.rl_return_std);
  EXPECT_EQ(a.has_best_archive, b.has_best_archive);
  EXPECT_EQ(a.best_archive_return_mean, b.best_archive_return_mean);
  EXPECT_EQ(a.best_archive_return_std, b.best_archive_return_std);
}

TEST(RunRecords, CurveRowsReadBackBitForBit) {
  const std::vector<CurveRow> rows = {Row(0, 12.345678901234567, false, 0), Row(5000, -0.1, true, 1e-300),
                                      Row(10000, 3284.4123456789, true, 3500.25)};
  std::string text = CurveHeader();
  for (const CurveRow& r : rows) text += CurveLine(r);
  auto back = ParseCurveCsv(text, "curve.csv");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) ExpectSameRow((*back)[i], rows[i]);
}

TEST(RunRecords, CurveNonFiniteReturnsAreNullAndReadBackAsNaN) {
  const std::string line = CurveLine(Row(100, NAN, false, 0));
  EXPECT_NE(line.find(",null,null,,"), std::string::npos) << line;
  auto back = ParseCurveCsv(CurveHeader() + line, "curve.csv");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_TRUE(std::isnan((*back)[0].rl_return_mean));
}

TEST(RunRecords, CurveColumnsByNameAndAnUnfinishedLastLineLeftOut) {
  // Columns in another order, one more column, and a last row still being written.
  const std::string text =
      "rl_return_std,extra,counted_steps,total_env_steps,wall_seconds,rl_return_mean,best_archive_return_mean,"
      "best_archive_return_std\n"
      "1,x,0,0,0.5,10,,\n"
      "2,y,5000,6000,1.5,20,30,3\n"
      "3,z,10000,1";
  auto back = ParseCurveCsv(text, "curve.csv");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ((*back)[1].counted_steps, 5000);
  EXPECT_EQ((*back)[1].rl_return_std, 2);
  EXPECT_TRUE((*back)[1].has_best_archive);
  EXPECT_EQ((*back)[1].best_archive_return_mean, 30);
  EXPECT_FALSE((*back)[0].has_best_archive);
}

TEST(RunRecords, BadCurvesNameTheFileLineAndColumn) {
  const std::string header = CurveHeader();
  auto no_column = ParseCurveCsv("counted_steps,total_env_steps\n1,2\n", "a/curve.csv");
  ASSERT_FALSE(no_column.ok());
  EXPECT_EQ(no_column.status().message(), "a/curve.csv: no column wall_seconds");
  auto bad = ParseCurveCsv(header + "0,0,0,1,1,,\n100,abc,0,1,1,,\n", "a/curve.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "a/curve.csv:3: total_env_steps: not a number: 'abc'");
  auto no_rows = ParseCurveCsv(header, "a/curve.csv");
  ASSERT_FALSE(no_rows.ok());
  EXPECT_EQ(no_rows.status().message(), "a/curve.csv: no rows");
}

GenerationRecord SampleGeneration(bool clustered) {
  GenerationRecord g;
  g.generation = 7;
  g.counted_steps = 61000;
  g.total_env_steps = 70500;
  g.counted_steps_end = 62000;
  g.total_env_steps_end = 73000;
  g.f_before = 261.123456789;
  ChildRecord dopm;
  dopm.id = 70;
  dopm.op = "dopm";
  dopm.mutated = true;
  dopm.winner = "minus";
  dopm.rounds = {{0.01, 1, 250.5, 262.25}, {0.005, 0.5, 255, NAN}};
  dopm.fitness = 262.25;
  ChildRecord sgd;
  sgd.id = 71;
  sgd.op = "sgd";
  sgd.fitness = NAN;
  g.children = {dopm, sgd};
  g.archive = {{3, 400.5}, {70, 262.25}};
  if (clustered) g.assignment = {1, 0};
  g.evicted = {12};
  g.archive_elites = {3};
  g.elites = {3, -1};
  g.elite_returns = {401.5, 99};
  g.elite_steps = {1000, 250};
  return g;
}

TEST(RunRecords, GenerationsReadBackWhole) {
  for (bool clustered : {true, false}) {
    const GenerationRecord g = SampleGeneration(clustered);
    auto back = ParseGenerationsJsonl(GenerationJson(g) + GenerationJson(g), "generations.jsonl");
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    ASSERT_EQ(back->size(), 2u);
    const GenerationRecord& r = (*back)[1];
    EXPECT_EQ(GenerationJson(r), GenerationJson(g)) << "written again, the same line";
    EXPECT_EQ(r.assignment, g.assignment);
    ASSERT_EQ(r.children.size(), 2u);
    EXPECT_TRUE(r.children[0].mutated);
    EXPECT_EQ(r.children[0].winner, "minus");
    ASSERT_EQ(r.children[0].rounds.size(), 2u);
    EXPECT_TRUE(std::isnan(r.children[0].rounds[1].f_minus));
    EXPECT_FALSE(r.children[1].mutated);
    EXPECT_TRUE(std::isnan(r.children[1].fitness));
    EXPECT_EQ(r.elites, g.elites);
    EXPECT_EQ(r.elite_returns, g.elite_returns);
  }
}

TEST(RunRecords, BadGenerationsNameTheLineAndAnUnfinishedLastLineIsLeftOut) {
  const std::string line = GenerationJson(SampleGeneration(true));
  auto partial = ParseGenerationsJsonl(line + "{\"generation\":8,\"coun", "g.jsonl");
  ASSERT_TRUE(partial.ok()) << partial.status().ToString();
  EXPECT_EQ(partial->size(), 1u);
  auto broken = ParseGenerationsJsonl(line + "{\"generation\":8}\n", "g.jsonl");
  ASSERT_FALSE(broken.ok());
  EXPECT_EQ(broken.status().message(), "g.jsonl:2: no counted_steps (or not a number)");
  auto not_json = ParseGenerationsJsonl("[1,2]\n", "g.jsonl");
  ASSERT_FALSE(not_json.ok());
  EXPECT_EQ(not_json.status().message(), "g.jsonl:1: not a JSON object");
  auto empty = ParseGenerationsJsonl("", "g.jsonl");
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->empty());
}

TEST(RunRecords, OutputReadsBackWithAndWithoutABestElite) {
  OutputRecord o;
  o.output = "best_elite";
  o.rl_return_mean = 1878.167653363811;
  o.rl_return_std = 374.73357438665835;
  o.has_best_elite = true;
  o.best_elite_id = 618;
  o.best_elite_return_mean = 2114.8438193207862;
  o.best_elite_return_std = 576.69357123582063;
  o.counted_steps = 300000;
  o.total_env_steps = 563916;
  o.generations = 66;
  o.counting = "PAPER_LITERAL";
  o.wall_seconds = 9259.025527952999;
  o.updates = 275001;
  o.update_seconds = 8776.484759263994;
  for (bool elite : {true, false}) {
    o.has_best_elite = elite;
    if (!elite) o.output = "rl", o.best_elite_id = 0, o.best_elite_return_mean = o.best_elite_return_std = 0;
    auto back = ParseOutputJson(OutputJson(o), "output.json");
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    EXPECT_EQ(OutputJson(*back), OutputJson(o));
    EXPECT_EQ(back->has_best_elite, elite);
  }
  auto bad = ParseOutputJson("{\"output\":\"rl\"}", "run/output.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("run/output.json"), std::string::npos);
}

}  // namespace
}  // namespace lcerl::io
