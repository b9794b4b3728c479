// The records a run writes (docs/lcerl.md "Outputs"): curve.csv rows, generations.jsonl objects and output.json.
// One writer and one reader for each, so that every runner (reference, service, embedded TD3/DDPG) writes
// byte-identical files and every tool (report, sweep) reads them the same way. Numbers use the shortest exact form
// (cli.md: %.17g); JSON has no NaN/inf, so those are written as null and read back as NaN. Readers find columns
// and members by name (files with more of them still read) and leave out a last line without its newline (a run
// still writing it). Pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/util/status.h"

namespace lcerl::io {

// %.17g, or "null" when not finite.
std::string Num(double v);

// curve.csv: the header line and one row (each with its '\n'). The best-archive columns are empty without one.
std::string CurveHeader();
struct CurveRow {
  int64_t counted_steps = 0;  // the multiple of eval.interval_steps (or the budget) the row is for
  int64_t total_env_steps = 0;
  double wall_seconds = 0;
  double rl_return_mean = 0, rl_return_std = 0;
  bool has_best_archive = false;
  double best_archive_return_mean = 0, best_archive_return_std = 0;
};
std::string CurveLine(const CurveRow& row);
// curve.csv's rows; InvalidArgument naming path, line and column for a missing column or a bad number, or when
// there is no row.
StatusOr<std::vector<CurveRow>> ParseCurveCsv(const std::string& text, const std::string& path);

// One generation of Algorithm 1, as generations.jsonl records it.
struct MutationRoundRecord {
  double sigma = 0, alpha = 0, f_plus = 0, f_minus = 0;
};
struct ChildRecord {
  int64_t id = 0;
  std::string op;  // "dopm" | "proximal" | "sgd"
  bool mutated = false;  // proximal/DOPM: winner and rounds below are set
  std::string winner;
  std::vector<MutationRoundRecord> rounds;
  double fitness = 0;
};
struct ArchiveRecord {
  int64_t id = 0;
  double fitness = 0;
};
struct GenerationRecord {
  int64_t generation = 0;
  int64_t counted_steps = 0, total_env_steps = 0;          // at the generation's start
  int64_t counted_steps_end = 0, total_env_steps_end = 0;  // after its elites
  double f_before = 0;
  std::vector<ChildRecord> children;
  std::vector<ArchiveRecord> archive;  // after insertion, in archive order
  std::vector<int> assignment;         // cluster of each archive entry (empty without clustering)
  std::vector<int64_t> evicted, archive_elites, elites;
  std::vector<double> elite_returns;   // of the elite episodes run (the budget may cut the list and the last one)
  std::vector<int64_t> elite_steps;
};
std::string GenerationJson(const GenerationRecord& record);  // one line, with '\n'
// generations.jsonl's records (none for an empty file); InvalidArgument naming path and line.
StatusOr<std::vector<GenerationRecord>> ParseGenerationsJsonl(const std::string& text, const std::string& path);

// output.json (Algorithm 1 lines 37-38).
struct OutputRecord {
  std::string output;  // OutputActorName
  double rl_return_mean = 0, rl_return_std = 0;
  bool has_best_elite = false;
  int64_t best_elite_id = 0;
  double best_elite_return_mean = 0, best_elite_return_std = 0;
  int64_t counted_steps = 0, total_env_steps = 0, generations = 0;
  std::string counting;  // StepCounting name
  double wall_seconds = 0;
  int64_t updates = 0;        // TD3 updates of the RL actor
  double update_seconds = 0;  // wall time inside them (the learner's busy time)
};
std::string OutputJson(const OutputRecord& record);
StatusOr<OutputRecord> ParseOutputJson(const std::string& text, const std::string& path);

}  // namespace lcerl::io
