#include "deploy/cli/report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include "common/config/config.h"
#include "common/io/svg_chart.h"
#include "common/util/args.h"
#include "deploy/cli/rank_sum.h"

namespace lcerl {
namespace {

namespace fs = std::filesystem;
constexpr const char* kProgram = "lcerl report";

struct CurveRow {
  int64_t counted_steps = 0;
  int64_t total_env_steps = 0;
  double wall_seconds = 0;
  double rl_return = NAN;       // mean over eval.episodes
  double archive_return = NAN;  // best archive actor's; NaN for TD3/DDPG and before the first generation
  // The run's return at this row: the better of its two actors, as the paper's output choice (Alg. 1 l. 37-38).
  double best() const { return std::isfinite(archive_return) ? std::max(rl_return, archive_return) : rl_return; }
};

// What the fitness chart shows of one generations.jsonl record (docs/lcerl.md, "Outputs").
struct GenerationRow {
  int64_t generation = 0;
  double f_before = NAN;                                  // the RL actor's fitness when the generation started
  std::vector<std::pair<std::string, double>> children;  // operator ("dopm", "proximal", "sgd"), fitness
  double best_archive = NAN;                              // the archive's best fitness after insertion
};

struct Run {
  std::string dir;
  std::string task;
  std::string algorithm;  // with ablations, e.g. "LCERL (no late start)"
  std::string counting;   // PAPER_LITERAL | EVERY_STEP: results of the two are not comparable
  uint64_t seed = 0;
  std::vector<CurveRow> curve;  // at least one row
  std::vector<GenerationRow> generations;  // LCERL's generations.jsonl; empty for TD3/DDPG or without the file
};

// The runs of one algorithm on one task: the unit of a table row, a chart line and a test sample.
struct Group {
  std::string task, algorithm, counting;
  std::vector<const Run*> runs;
};

StatusOr<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Ablations run as LCERL with switches (deploy/configs/lcerl_*.pbtxt); grouping them with LCERL would average
// different algorithms.
std::string AlgorithmLabel(const config::RunConfig& c) {
  std::string label = config::Algorithm_Name(c.algorithm());
  if (c.algorithm() != config::LCERL) return label;
  std::vector<std::string> variants;
  if (!c.lcerl().late_start()) variants.push_back("no late start");
  if (c.lcerl().early_stop_fraction() > 0) variants.push_back("early stop");
  if (c.lcerl().mutation() == config::PROXIMAL) variants.push_back("proximal");
  if (!c.lcerl().clustering()) variants.push_back("no cluster");
  for (size_t i = 0; i < variants.size(); ++i) label += (i == 0 ? " (" : ", ") + variants[i];
  return variants.empty() ? label : label + ")";
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

StatusOr<std::vector<CurveRow>> ParseCurve(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) return Status::InvalidArgument(path + ": empty file");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  // Columns by name (docs/cli.md), so that columns added later do not break old reports.
  const std::vector<std::string> header = SplitCsvLine(line);
  const std::vector<std::string> wanted = {"counted_steps",  "total_env_steps",         "wall_seconds",
                                           "rl_return_mean", "best_archive_return_mean"};
  std::vector<size_t> col;
  for (const std::string& name : wanted) {
    auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) return Status::InvalidArgument(path + ": no column " + name);
    col.push_back(static_cast<size_t>(it - header.begin()));
  }
  std::vector<CurveRow> rows;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsvLine(line);
    double v[5];
    for (size_t k = 0; k < col.size(); ++k) {
      const std::string cell = col[k] < cells.size() ? cells[col[k]] : "";
      const bool may_be_empty = k == 4;
      if (cell.empty() && may_be_empty) {
        v[k] = NAN;
        continue;
      }
      char* end = nullptr;
      v[k] = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0' || (!may_be_empty && !std::isfinite(v[k])))
        return Status::InvalidArgument(path + ":" + std::to_string(line_no) + ": " + wanted[k] + ": not a number: '" +
                                       cell + "'");
    }
    rows.push_back({static_cast<int64_t>(v[0]), static_cast<int64_t>(v[1]), v[2], v[3], v[4]});
  }
  if (rows.empty()) return Status::InvalidArgument(path + ": no rows");
  return rows;
}

// A JSON number, or NaN for null (run_records.h writes non-finite values as null).
bool JsonNumber(const google::protobuf::Value& v, double* out) {
  if (v.kind_case() == google::protobuf::Value::kNullValue) return *out = NAN, true;
  if (v.kind_case() != google::protobuf::Value::kNumberValue) return false;
  *out = v.number_value();
  return true;
}

// The member `name` of a JSON object, or null if v is not an object or has no such member.
const google::protobuf::Value* Member(const google::protobuf::Value& v, const char* name) {
  if (!v.has_struct_value()) return nullptr;
  auto it = v.struct_value().fields().find(name);
  return it == v.struct_value().fields().end() ? nullptr : &it->second;
}

StatusOr<GenerationRow> ParseGeneration(const std::string& line) {
  using google::protobuf::Value;
  Value record;
  if (!google::protobuf::util::JsonStringToMessage(line, &record).ok() || !record.has_struct_value())
    return Status::InvalidArgument("not a JSON object");
  GenerationRow row;
  double generation = NAN;
  const Value* g = Member(record, "generation");
  if (g == nullptr || !JsonNumber(*g, &generation) || !std::isfinite(generation))
    return Status::InvalidArgument("no generation number");
  row.generation = static_cast<int64_t>(generation);
  const Value* f = Member(record, "f_before");
  if (f == nullptr || !JsonNumber(*f, &row.f_before)) return Status::InvalidArgument("no f_before");
  const Value* children = Member(record, "children");
  if (children == nullptr || !children->has_list_value()) return Status::InvalidArgument("no children list");
  for (const Value& child : children->list_value().values()) {
    const Value* op = Member(child, "operator");
    const Value* fitness = Member(child, "fitness");
    double value = NAN;
    if (op == nullptr || op->kind_case() != Value::kStringValue || fitness == nullptr || !JsonNumber(*fitness, &value))
      return Status::InvalidArgument("a child without operator or fitness");
    row.children.emplace_back(op->string_value(), value);
  }
  const Value* archive = Member(record, "archive");
  if (archive == nullptr || !archive->has_list_value()) return Status::InvalidArgument("no archive list");
  for (const Value& entry : archive->list_value().values()) {
    const Value* fitness = Member(entry, "fitness");
    double value = NAN;
    if (fitness == nullptr || !JsonNumber(*fitness, &value))
      return Status::InvalidArgument("an archive entry without fitness");
    if (std::isfinite(value) && !(value <= row.best_archive)) row.best_archive = value;
  }
  return row;
}

// A run still being written may end in a line that is not complete yet: that line is left out, with a warning.
StatusOr<std::vector<GenerationRow>> ParseGenerations(const std::string& text, const std::string& path) {
  std::vector<GenerationRow> rows;
  size_t start = 0;
  for (int line_no = 1; start < text.size(); ++line_no) {
    const size_t end = text.find('\n', start);
    const bool complete = end != std::string::npos;
    std::string line = text.substr(start, complete ? end - start : std::string::npos);
    start = complete ? end + 1 : text.size();
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    auto row = ParseGeneration(line);
    if (!row.ok() && !complete) {
      std::fprintf(stderr, "%s: warning: %s:%d: incomplete last line left out\n", kProgram, path.c_str(), line_no);
      break;
    }
    if (!row.ok()) return Status::InvalidArgument(path + ":" + std::to_string(line_no) + ": " + row.status().message());
    rows.push_back(std::move(*row));
  }
  return rows;
}

StatusOr<Run> LoadRun(const std::string& dir) {
  const std::string config_path = dir + "/config.pbtxt", curve_path = dir + "/curve.csv";
  auto config_text = ReadFile(config_path);
  if (!config_text.ok()) return config_text.status();
  config::RunConfig config;
  if (Status s = config::ParseRunConfigText(*config_text, config_path, &config); !s.ok()) return s;
  auto curve_text = ReadFile(curve_path);
  if (!curve_text.ok()) return curve_text.status();
  auto curve = ParseCurve(*curve_text, curve_path);
  if (!curve.ok()) return curve.status();
  Run run;
  run.dir = dir;
  run.task = config.task().name();
  run.algorithm = AlgorithmLabel(config);
  run.counting = config::StepCounting_Name(config.budget().counting());
  run.seed = config.seed();
  run.curve = std::move(*curve);
  const std::string generations_path = dir + "/generations.jsonl";
  if (fs::exists(generations_path)) {
    auto generations_text = ReadFile(generations_path);
    if (!generations_text.ok()) return generations_text.status();
    auto generations = ParseGenerations(*generations_text, generations_path);
    if (!generations.ok()) return generations.status();
    run.generations = std::move(*generations);
  }
  return run;
}

// A DIR argument is a run directory (config.pbtxt and curve.csv), or a tree holding run directories
// (`lcerl report runs/`).
StatusOr<std::vector<std::string>> FindRunDirs(const std::string& arg) {
  std::error_code ec;
  if (!fs::is_directory(arg, ec)) return Status::NotFound(arg + ": not a directory");
  if (fs::exists(fs::path(arg) / "config.pbtxt") || fs::exists(fs::path(arg) / "curve.csv")) return std::vector{arg};
  std::vector<std::string> dirs;
  for (auto it = fs::recursive_directory_iterator(arg, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_directory() && fs::exists(it->path() / "config.pbtxt") && fs::exists(it->path() / "curve.csv"))
      dirs.push_back(it->path().string());
  if (dirs.empty()) return Status::NotFound(arg + ": no run directory (config.pbtxt and curve.csv) in it");
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

double Mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? NAN : sum / v.size();
}

// Sample standard deviation (n - 1): seeds are a sample of the algorithm's possible runs.
double SampleStd(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  const double m = Mean(v);
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / (v.size() - 1));
}

std::string Format(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

// "1234.5 ± 67.8", or the mean alone for a single seed.
std::string MeanStd(const std::vector<double>& v, const char* format = "%.1f") {
  const double sd = SampleStd(v);
  return Format(format, Mean(v)) + (std::isfinite(sd) ? " ± " + Format(format, sd) : "");
}

std::vector<double> FinalValues(const Group& g, double (*get)(const CurveRow&)) {
  std::vector<double> v;
  for (const Run* r : g.runs) v.push_back(get(r->curve.back()));
  return v;
}

// Mean and std over seeds at the counted steps every seed has a row for (seeds of one config share the grid).
io::ChartSeries CurveSeries(const Group& g) {
  std::map<int64_t, std::vector<double>> at_step;
  for (const Run* r : g.runs)
    for (const CurveRow& row : r->curve) at_step[row.counted_steps].push_back(row.best());
  io::ChartSeries s;
  s.label = g.algorithm + (g.runs.size() > 1 ? " (" + std::to_string(g.runs.size()) + " seeds)" : " (1 seed)");
  for (const auto& [step, values] : at_step) {
    if (values.size() != g.runs.size()) continue;
    s.x.push_back(static_cast<double>(step));
    s.y.push_back(Mean(values));
    if (g.runs.size() > 1) s.band.push_back(SampleStd(values));
  }
  return s;
}

std::string ChartFileName(const std::string& task) {
  std::string name = "curves_";
  for (char c : task) name += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.') ? c : '_';
  return name + ".svg";
}

// The operators' names in generations.jsonl, as the paper writes them.
std::string OperatorLabel(const std::string& op) {
  if (op == "dopm") return "DOPM children";
  if (op == "sgd") return "SGD children";
  return op + " children";
}

// One run's generations: the RL actor's fitness when each started (f_before), every child's fitness as a point
// per operator (shifted a little left and right of the generation so the operators do not hide each other), and
// the best fitness in the archive after insertion.
io::LineChart FitnessChart(const Run& run) {
  io::LineChart chart;
  chart.title = run.task + ", " + run.algorithm + ", seed " + std::to_string(run.seed) + ": fitness per generation";
  chart.x_label = "generation";
  chart.y_label = "fitness (mean return)";
  chart.integer_x = true;
  io::ChartSeries f_before{"RL actor (f_before)", {}, {}, {}};
  io::ChartSeries best{"best in archive", {}, {}, {}};
  std::vector<std::string> operators;  // in order of first appearance
  std::map<std::string, io::ChartSeries> children;
  for (const GenerationRow& g : run.generations)
    for (const auto& [op, fitness] : g.children)
      if (children.emplace(op, io::ChartSeries{OperatorLabel(op), {}, {}, {}, io::SeriesStyle::kPoints}).second)
        operators.push_back(op);
  for (const GenerationRow& g : run.generations) {
    const double x = static_cast<double>(g.generation);
    f_before.x.push_back(x), f_before.y.push_back(g.f_before);
    best.x.push_back(x), best.y.push_back(g.best_archive);
    for (const auto& [op, fitness] : g.children) {
      const size_t k = std::find(operators.begin(), operators.end(), op) - operators.begin();
      const double shift = operators.size() > 1 ? 0.24 * (double(k) / (operators.size() - 1) - 0.5) : 0;
      children[op].x.push_back(x + shift), children[op].y.push_back(fitness);
    }
  }
  chart.series.push_back(std::move(f_before));
  for (const std::string& op : operators) chart.series.push_back(std::move(children[op]));
  chart.series.push_back(std::move(best));
  return chart;
}

std::string FileNamePart(const std::string& text) {
  std::string part;
  for (char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.') part += c;
    else if (!part.empty() && part.back() != '_') part += '_';
  }
  while (!part.empty() && part.back() == '_') part.pop_back();
  return part;
}

// fitness_<task>_<algorithm>_seed<seed>.svg, numbered if two runs would share it (the same seed twice).
std::string FitnessChartFileName(const Run& run, std::set<std::string>* taken) {
  const std::string stem =
      "fitness_" + FileNamePart(run.task) + "_" + FileNamePart(run.algorithm) + "_seed" + std::to_string(run.seed);
  std::string name = stem + ".svg";
  for (int n = 2; !taken->insert(name).second; ++n) name = stem + "_" + std::to_string(n) + ".svg";
  return name;
}

Status WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) return Status::IOError(path + ": write failed");
  return Status::OK();
}

// A fitness chart of one run: its Markdown caption and file name.
struct FitnessChartLink {
  std::string caption, file;
};

std::string MarkdownReport(const std::vector<Group>& groups, size_t run_count,
                           const std::map<std::string, std::string>& charts,
                           const std::vector<FitnessChartLink>& fitness_charts) {
  std::string md = "# Results\n\n";
  md += std::to_string(run_count) + " runs in " + std::to_string(groups.size()) +
        " groups (task, algorithm, step counting). Final return: the last curve row's (the budget) evaluation "
        "return of the better of the RL actor and the best archive actor (the RL actor alone for TD3/DDPG), "
        "mean ± sample std over seeds. Total env steps and wall time: mean over seeds.\n\n";
  md += "## Final returns\n\n";
  md += "| task | algorithm | step counting | seeds | counted steps | final return | RL actor return | "
        "total env steps | wall time (s) |\n";
  md += "|---|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const Group& g : groups) {
    // Unequal budgets (an unfinished run) show as a range rather than a mean nobody ran.
    const std::vector<double> counted = FinalValues(g, [](const CurveRow& r) { return double(r.counted_steps); });
    const auto [fewest, most] = std::minmax_element(counted.begin(), counted.end());
    const std::string counted_cell =
        Format("%.0f", *fewest) + (*fewest == *most ? "" : "–" + Format("%.0f", *most));
    md += "| " + g.task + " | " + g.algorithm + " | " + g.counting + " | " + std::to_string(g.runs.size()) +
          " | " + counted_cell + " | " +
          MeanStd(FinalValues(g, [](const CurveRow& r) { return r.best(); })) + " | " +
          MeanStd(FinalValues(g, [](const CurveRow& r) { return r.rl_return; })) + " | " +
          Format("%.0f", Mean(FinalValues(g, [](const CurveRow& r) { return double(r.total_env_steps); }))) +
          " | " + Format("%.0f", Mean(FinalValues(g, [](const CurveRow& r) { return r.wall_seconds; }))) + " |\n";
  }

  md += "\n## Wilcoxon rank-sum tests\n\n";
  md += "Two-sided Wilcoxon rank-sum (Mann-Whitney U) test of the final returns over seeds, per task and pair of "
        "algorithms (the paper's Table IV). W: rank sum of A in the pooled sample (ties get mid-ranks); U = W - "
        "n_A (n_A + 1) / 2; A > B when U > n_A n_B / 2. Method: exact (no ties, both samples under 50 seeds) or "
        "normal approximation with tie-corrected variance and continuity correction.\n\n";
  md += "| task | A | B | n_A | n_B | W | U | p | method |\n|---|---|---|---:|---:|---:|---:|---:|---|\n";
  size_t tests = 0;
  for (size_t i = 0; i < groups.size(); ++i)
    for (size_t j = i + 1; j < groups.size(); ++j) {
      if (groups[i].task != groups[j].task) continue;
      auto r = RankSumTest(FinalValues(groups[i], [](const CurveRow& c) { return c.best(); }),
                           FinalValues(groups[j], [](const CurveRow& c) { return c.best(); }));
      if (!r.ok()) continue;  // a non-finite final return; the table above shows it
      ++tests;
      md += "| " + groups[i].task + " | " + groups[i].algorithm + " | " + groups[j].algorithm + " | " +
            std::to_string(r->n1) + " | " + std::to_string(r->n2) + " | " + Format("%g", r->rank_sum) + " | " +
            Format("%g", r->u) + " | " + Format("%.4g", r->p_value) + " | " +
            (r->exact ? "exact" : "normal approximation") + " |\n";
    }
  if (tests == 0) md += "| (no task with two algorithms) | | | | | | | | |\n";

  md += "\n## Learning curves\n\nMean over seeds with a ±1 std band, x: counted steps.\n\n";
  for (const auto& [task, file] : charts) md += "![" + task + "](" + file + ")\n\n";
  if (!fitness_charts.empty()) {
    md += "## Fitness per generation\n\nPer LCERL run, from its generations.jsonl: the RL actor's fitness when the "
          "generation started (f_before), each child's fitness by operator (DOPM or proximal mutation, SGD), and "
          "the best fitness in the archive after insertion. Fitness: mean return of lcerl.fitness_episodes "
          "noise-free episodes.\n\n";
    for (const FitnessChartLink& link : fitness_charts) md += "![" + link.caption + "](" + link.file + ")\n\n";
  }
  return md;
}

}  // namespace

int RunReportCommand(int argc, char** argv) {
  std::string out_dir = "report";
  ArgParser p(kProgram,
              "Results across runs and seeds: report.md (final returns, Wilcoxon rank-sum tests between\n"
              "algorithms), one SVG learning-curve chart per task and one fitness-per-generation SVG per LCERL\n"
              "run (from its generations.jsonl), written into --out. Each DIR is a run directory (config.pbtxt,\n"
              "curve.csv, optionally generations.jsonl) or a directory holding run directories.");
  p.AddString("out", &out_dir, "output directory");
  std::string unused;  // declared for --help only: the directories are taken out of argv below
  p.AddPositional("DIR...", &unused, "run directories, or directories holding them", false);
  // ArgParser's positionals are fixed in number; the run directories are not, so they are taken out first.
  std::vector<char*> flags = {argv[0], argv[1]};
  std::vector<std::string> dir_args;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("-", 0) == 0) {
      flags.push_back(argv[i]);
      if (arg == "--out" && i + 1 < argc) flags.push_back(argv[++i]);
    } else {
      dir_args.push_back(arg);
    }
  }
  if (auto exit_code = ParseCommandLine(p, kProgram, static_cast<int>(flags.size()), flags.data(), 2)) return *exit_code;
  if (dir_args.empty()) return UsageError(kProgram, Status::InvalidArgument("no run directory given"));

  std::vector<Run> runs;
  std::set<std::string> seen;
  for (const std::string& arg : dir_args) {
    auto dirs = FindRunDirs(arg);
    if (!dirs.ok()) return UsageError(kProgram, dirs.status());
    for (const std::string& dir : *dirs) {
      if (!seen.insert(fs::weakly_canonical(dir).string()).second) continue;  // named twice
      auto run = LoadRun(dir);
      if (!run.ok()) return UsageError(kProgram, run.status());
      runs.push_back(std::move(*run));
    }
  }

  std::map<std::tuple<std::string, std::string, std::string>, Group> by_key;  // sorted: task, then algorithm
  for (const Run& r : runs) {
    Group& g = by_key[{r.task, r.algorithm, r.counting}];
    g.task = r.task, g.algorithm = r.algorithm, g.counting = r.counting;
    for (const Run* other : g.runs)
      if (other->seed == r.seed)
        std::fprintf(stderr, "%s: warning: %s and %s are both seed %llu of %s on %s\n", kProgram, other->dir.c_str(),
                     r.dir.c_str(), static_cast<unsigned long long>(r.seed), r.algorithm.c_str(), r.task.c_str());
    g.runs.push_back(&r);
  }
  std::vector<Group> groups;
  for (auto& [key, g] : by_key) {
    for (const Run* r : g.runs)
      if (r->curve.back().counted_steps != g.runs.front()->curve.back().counted_steps)
        std::fprintf(stderr, "%s: warning: runs of %s on %s end at different counted steps (%s: %lld, %s: %lld); "
                     "the final returns compare different budgets and the curves stop at the shortest\n",
                     kProgram, g.algorithm.c_str(), g.task.c_str(), g.runs.front()->dir.c_str(),
                     static_cast<long long>(g.runs.front()->curve.back().counted_steps), r->dir.c_str(),
                     static_cast<long long>(r->curve.back().counted_steps));
    groups.push_back(std::move(g));
  }

  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return std::fprintf(stderr, "%s: %s: cannot create: %s\n", kProgram, out_dir.c_str(), ec.message().c_str()), 1;
  std::map<std::string, std::string> charts;  // task -> file name
  for (const Group& g : groups) charts[g.task] = ChartFileName(g.task);
  for (const auto& [task, file] : charts) {
    io::LineChart chart;
    chart.title = task + ": evaluation return";
    chart.x_label = "counted steps";
    chart.y_label = "return";
    for (const Group& g : groups) {
      if (g.task != task) continue;
      chart.series.push_back(CurveSeries(g));
      if (g.counting != "PAPER_LITERAL") chart.series.back().label += " [" + g.counting + "]";
    }
    if (Status s = WriteFile(out_dir + "/" + file, io::RenderSvg(chart)); !s.ok())
      return std::fprintf(stderr, "%s: %s\n", kProgram, s.ToString().c_str()), 1;
  }
  std::vector<FitnessChartLink> fitness_charts;
  std::set<std::string> taken;
  for (const Group& g : groups)  // in table order: task, then algorithm
    for (const Run* r : g.runs) {
      if (r->generations.empty()) continue;
      fitness_charts.push_back({r->task + ", " + r->algorithm + ", seed " + std::to_string(r->seed) + " (" + r->dir +
                                    ")",
                                FitnessChartFileName(*r, &taken)});
      if (Status s = WriteFile(out_dir + "/" + fitness_charts.back().file, io::RenderSvg(FitnessChart(*r)));
          !s.ok())
        return std::fprintf(stderr, "%s: %s\n", kProgram, s.ToString().c_str()), 1;
    }
  const std::string md = MarkdownReport(groups, runs.size(), charts, fitness_charts);
  if (Status s = WriteFile(out_dir + "/report.md", md); !s.ok())
    return std::fprintf(stderr, "%s: %s\n", kProgram, s.ToString().c_str()), 1;
  std::printf("%s", md.c_str());
  std::fprintf(stderr, "%s: %zu runs; wrote %s/report.md, %zu learning-curve and %zu fitness chart(s)\n", kProgram,
               runs.size(), out_dir.c_str(), charts.size(), fitness_charts.size());
  return 0;
}

}  // namespace lcerl
