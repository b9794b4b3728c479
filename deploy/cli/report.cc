#include "deploy/cli/report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "common/util/text.h"
#include "common/config/config.h"
#include "common/io/eval_scalars.h"
#include "common/io/metrics_writer.h"
#include "common/io/run_records.h"
#include "common/io/svg_chart.h"
#include "common/util/args.h"
#include "deploy/cli/rank_sum.h"
#include "deploy/cli/state_density.h"
#include "deploy/cli/statistics.h"
#include "deploy/cli/sweep_plan.pb.h"
#include <google/protobuf/text_format.h>

namespace lcerl {
namespace {

namespace fs = std::filesystem;
constexpr const char* kProgram = "lcerl report";

// The run's return at a curve row: the better of its two actors, as the paper's output choice (Alg. 1 l. 37-38).
double BestReturn(const io::CurveRow& r) {
  return r.has_best_archive && std::isfinite(r.best_archive_return_mean)
             ? std::max(r.rl_return_mean, r.best_archive_return_mean)
             : r.rl_return_mean;
}

// The archive's best fitness after a generation's insertion; NaN for an empty archive.
double BestInArchive(const io::GenerationRecord& g) {
  double best = NAN;
  for (const io::ArchiveRecord& a : g.archive)
    if (std::isfinite(a.fitness) && !(a.fitness <= best)) best = a.fitness;
  return best;
}

// One value per counted step (or per test day) of one run.
using StepSeries = std::vector<std::pair<int64_t, double>>;

struct Run {
  std::string dir;
  std::string task;
  std::string algorithm;  // with ablations, e.g. "LCERL (no late start)"; a sweep's arm name
  int order = 0;          // a sweep's arm index (the plan's order in tables); 0 otherwise"
  std::string counting;   // PAPER_LITERAL | EVERY_STEP: results of the two are not comparable
  uint64_t seed = 0;
  int64_t budget = 0;           // budget.counted_steps
  std::vector<io::CurveRow> curve;  // at least one row
  std::vector<io::GenerationRecord> generations;  // LCERL's generations.jsonl; empty for TD3/DDPG or without it
  // From metrics/*.csv, by counted step (empty for runs that kept no metrics): the learner's state at each
  // evaluation, as the paper's Fig. 9 plots it.
  StepSeries mean_q, critic_loss;
  // From memg_test_days.csv (`lcerl eval --split test --out RUN`): the cumulative test cost (k$) after each day.
  StepSeries memg_cumulative_cost;
  // From states.csv, with --kde-dims: the two observation coordinates of every recorded step.
  std::vector<double> state_x, state_y;
};

// The runs of one algorithm on one task: the unit of a table row, a chart line and a test sample.
struct Group {
  std::string task, algorithm, counting;
  std::vector<const Run*> runs;
};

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

// The learner's tags from every metrics/<role>.csv of the run (the reference runner's, the embedded trainer's or
// the service learner's, whichever wrote them), one value per step.
Status LoadLearnerMetrics(const std::string& dir, Run* run) {
  std::error_code ec;
  if (!fs::is_directory(dir + "/metrics", ec)) return Status::OK();
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir + "/metrics", ec))
    if (entry.is_regular_file() && entry.path().extension() == ".csv") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  std::map<int64_t, double> mean_q, critic_loss;
  for (const std::string& file : files) {
    auto text = ReadTextFile(file);
    if (!text.ok()) return text.status();
    auto rows = io::ParseMetricsCsv(*text, file);
    if (!rows.ok()) return rows.status();
    for (const io::MetricRow& row : *rows) {
      if (row.tag == io::kMeanQTag) mean_q[row.step] = row.value;
      if (row.tag == io::kCriticLossTag) critic_loss[row.step] = row.value;
    }
  }
  run->mean_q.assign(mean_q.begin(), mean_q.end());
  run->critic_loss.assign(critic_loss.begin(), critic_loss.end());
  return Status::OK();
}

// The cumulative cost after each test day from the run's memg_test_days.csv, if it has one (MEMG-v0 runs
// evaluated with `lcerl eval --split test --out RUN`).
Status LoadMemgTestCost(const std::string& dir, Run* run) {
  const std::string path = dir + "/memg_test_days.csv";
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Status::OK();
  auto text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  std::istringstream in(*text);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream cells(line); std::getline(cells, cell, ',');) header.push_back(cell);
  const auto order = std::find(header.begin(), header.end(), "order") - header.begin();
  const auto cost = std::find(header.begin(), header.end(), "cumulative_cost_kusd") - header.begin();
  if (order == static_cast<long>(header.size()) || cost == static_cast<long>(header.size()))
    return Status::InvalidArgument(path + ": no order or cumulative_cost_kusd column");
  for (int line_number = 2; std::getline(in, line); ++line_number) {
    std::vector<std::string> cells;
    for (std::stringstream row(line); std::getline(row, cell, ',');) cells.push_back(cell);
    char* end_order = nullptr;
    char* end_cost = nullptr;
    if (static_cast<long>(cells.size()) <= std::max(order, cost))
      return Status::InvalidArgument(path + ":" + std::to_string(line_number) + ": fewer columns than the header");
    const long long day = std::strtoll(cells[order].c_str(), &end_order, 10);
    const double value = std::strtod(cells[cost].c_str(), &end_cost);
    if (*end_order != '\0' || *end_cost != '\0' || cells[order].empty() || cells[cost].empty())
      return Status::InvalidArgument(path + ":" + std::to_string(line_number) + ": not a number");
    run->memg_cumulative_cost.emplace_back(day, value);
  }
  return Status::OK();
}

// The columns obs_<x> and obs_<y> of the run's states.csv (`lcerl eval --record-states`), if it has one.
Status LoadStates(const std::string& dir, int x, int y, Run* run) {
  const std::string path = dir + "/states.csv";
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Status::OK();
  auto text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  std::istringstream in(*text);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream cells(line); std::getline(cells, line, ',');) header.push_back(line);
  const auto column = [&](int index) {
    const auto it = std::find(header.begin(), header.end(), "obs_" + std::to_string(index));
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int cx = column(x), cy = column(y);
  if (cx < 0 || cy < 0)
    return Status::InvalidArgument(path + ": no column obs_" + std::to_string(cx < 0 ? x : y) +
                                   " (--kde-dims names observation indices the task has)");
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (in.eof() && !text->empty() && text->back() != '\n') break;  // a line still being written
    std::vector<std::string> cells;
    for (std::stringstream row(line); std::getline(row, line, ',');) cells.push_back(line);
    char* end = nullptr;
    if (static_cast<int>(cells.size()) <= std::max(cx, cy))
      return Status::InvalidArgument(path + ":" + std::to_string(line_number) + ": fewer columns than the header");
    const double vx = std::strtod(cells[cx].c_str(), &end);
    const bool x_ok = end != cells[cx].c_str() && *end == '\0';
    const double vy = std::strtod(cells[cy].c_str(), &end);
    if (!x_ok || end == cells[cy].c_str() || *end != '\0')
      return Status::InvalidArgument(path + ":" + std::to_string(line_number) + ": not a number in obs_" +
                                     std::to_string(x_ok ? y : x));
    run->state_x.push_back(vx), run->state_y.push_back(vy);
  }
  return Status::OK();
}

StatusOr<Run> LoadRun(const std::string& dir) {
  const std::string config_path = dir + "/config.pbtxt", curve_path = dir + "/curve.csv";
  auto config_text = ReadTextFile(config_path);
  if (!config_text.ok()) return config_text.status();
  config::RunConfig config;
  if (Status s = config::ParseRunConfigText(*config_text, config_path, &config); !s.ok()) return s;
  auto curve_text = ReadTextFile(curve_path);
  if (!curve_text.ok()) return curve_text.status();
  auto curve = io::ParseCurveCsv(*curve_text, curve_path);
  if (!curve.ok()) return curve.status();
  Run run;
  run.dir = dir;
  run.task = config.task().name();
  run.algorithm = AlgorithmLabel(config);
  run.counting = config::StepCounting_Name(config.budget().counting());
  run.seed = config.seed();
  run.budget = config.budget().counted_steps();
  run.curve = std::move(*curve);
  if (Status s = LoadLearnerMetrics(dir, &run); !s.ok()) return s;
  if (Status s = LoadMemgTestCost(dir, &run); !s.ok()) return s;
  // The fitness chart reads LCERL's records (f_before, its operators'); ERL's generations hold its population.
  const std::string generations_path = dir + "/generations.jsonl";
  if (config.algorithm() == config::LCERL && fs::exists(generations_path)) {
    auto generations_text = ReadTextFile(generations_path);
    if (!generations_text.ok()) return generations_text.status();
    auto generations = io::ParseGenerationsJsonl(*generations_text, generations_path);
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

using stats::Mean;
using stats::SampleStd;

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

std::vector<double> FinalValues(const Group& g, double (*get)(const io::CurveRow&)) {
  std::vector<double> v;
  for (const Run* r : g.runs) v.push_back(get(r->curve.back()));
  return v;
}

// Mean and std over seeds at the counted steps every seed has a value for (seeds of one config share the grid).
io::ChartSeries MeanOverSeeds(const std::string& algorithm, const std::vector<StepSeries>& seeds) {
  std::map<int64_t, std::vector<double>> at_step;
  for (const StepSeries& seed : seeds)
    for (const auto& [step, value] : seed) at_step[step].push_back(value);
  io::ChartSeries s;
  s.label = algorithm + (seeds.size() > 1 ? " (" + std::to_string(seeds.size()) + " seeds)" : " (1 seed)");
  for (const auto& [step, values] : at_step) {
    if (values.size() != seeds.size()) continue;
    s.x.push_back(static_cast<double>(step));
    s.y.push_back(Mean(values));
    if (seeds.size() > 1) s.band.push_back(SampleStd(values));
  }
  return s;
}

io::ChartSeries CurveSeries(const Group& g) {
  std::vector<StepSeries> seeds;
  for (const Run* r : g.runs) {
    seeds.emplace_back();
    for (const io::CurveRow& row : r->curve) seeds.back().emplace_back(row.counted_steps, BestReturn(row));
  }
  return MeanOverSeeds(g.algorithm, seeds);
}

// A per-step series of the group's seeds that have it (a learner metric, the test cost); nullopt when none do.
std::optional<io::ChartSeries> SeedMeanSeries(const Group& g, StepSeries Run::*metric) {
  std::vector<StepSeries> seeds;
  for (const Run* r : g.runs)
    if (!(r->*metric).empty()) seeds.push_back(r->*metric);
  if (seeds.empty()) return std::nullopt;
  return MeanOverSeeds(g.algorithm, seeds);
}

std::string ChartFileName(const std::string& task, const std::string& prefix = "curves_") {
  std::string name = prefix;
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
  for (const io::GenerationRecord& g : run.generations)
    for (const io::ChildRecord& c : g.children)
      if (children.emplace(c.op, io::ChartSeries{OperatorLabel(c.op), {}, {}, {}, io::SeriesStyle::kPoints}).second)
        operators.push_back(c.op);
  for (const io::GenerationRecord& g : run.generations) {
    const double x = static_cast<double>(g.generation);
    f_before.x.push_back(x), f_before.y.push_back(g.f_before);
    best.x.push_back(x), best.y.push_back(BestInArchive(g));
    for (const io::ChildRecord& c : g.children) {
      const size_t k = std::find(operators.begin(), operators.end(), c.op) - operators.begin();
      const double shift = operators.size() > 1 ? 0.24 * (double(k) / (operators.size() - 1) - 0.5) : 0;
      children[c.op].x.push_back(x + shift), children[c.op].y.push_back(c.fitness);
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

// stem.svg, numbered (stem_2.svg, ...) if another chart of the report has that name already.
std::string UniqueFileName(const std::string& stem, std::set<std::string>* taken) {
  std::string name = stem + ".svg";
  for (int n = 2; !taken->insert(name).second; ++n) name = stem + "_" + std::to_string(n) + ".svg";
  return name;
}

// fitness_<task>_<algorithm>_seed<seed>.svg (numbered if two runs would share it: the same seed twice).
std::string FitnessChartFileName(const Run& run, std::set<std::string>* taken) {
  return UniqueFileName(
      "fitness_" + FileNamePart(run.task) + "_" + FileNamePart(run.algorithm) + "_seed" + std::to_string(run.seed),
      taken);
}

Status WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) return Status::IOError(path + ": write failed");
  return Status::OK();
}

// A chart the report writes: its caption, its SVG file's name in --out, and the SVG itself (report.html inlines it).
struct Figure {
  std::string caption, file, svg;
};
struct Figures {
  std::vector<Figure> curves;    // one per task
  std::vector<Figure> learner;   // per task: mean Q and critic loss (Fig. 9), when some run kept metrics
  std::vector<Figure> fitness;   // one per LCERL run with a generations.jsonl
  std::vector<Figure> memg;      // per MEMG-v0 task with test-split results: cumulative test cost per arm (Fig. 12)
  std::vector<Figure> states;    // with --kde-dims: per task and arm with states.csv, visited-state density (Fig. 10)
};

// The report's chart sections in order, with what each shows: report.md and report.html both list them so.
struct FigureSection {
  const char* heading;
  const char* intro;
  const std::vector<Figure>* figures;
};
std::vector<FigureSection> Sections(const Figures& figures) {
  return {
      {"Learning curves", "Mean over seeds with a ±1 std band, x: counted steps.", &figures.curves},
      {"Critic over the run (the paper's Fig. 9)",
       "From each run's metrics/*.csv, at each evaluation: the mean Q1(s, π(s)) over the minibatch of the latest "
       "actor update, and the latest update's critic loss (the two critics' mean squared TD errors, summed; one "
       "minibatch, so single points are noisy). Mean over the seeds that kept metrics (the legend counts them) "
       "with a ±1 std band, x: counted steps. Arms whose runs kept no metrics are left out.",
       &figures.learner},
      {"Cumulative test cost (the paper's Fig. 12)",
       "Per arm whose runs hold a memg_test_days.csv (`lcerl eval --actor RUN/final_actor.pb --config "
       "RUN/config.pbtxt --split test --out RUN`): the cost summed over the test days in order, mean over those "
       "seeds with a ±1 std band.",
       &figures.memg},
      {"Visited states (the paper's Fig. 10)",
       "Per arm, a Gaussian kernel density estimate (Scott's bandwidth per axis) of two observation coordinates "
       "over every step each run recorded in its states.csv (`lcerl eval --record-states`), all seeds pooled; one "
       "grid range per task, a colour scale per map.",
       &figures.states},
      {"Fitness per generation",
       "Per LCERL run, from its generations.jsonl: the RL actor's fitness when the generation started (f_before), "
       "each child's fitness by operator (DOPM or proximal mutation, SGD), and the best fitness in the archive "
       "after insertion. Fitness: mean return of lcerl.fitness_episodes noise-free episodes.",
       &figures.fitness},
  };
}

// The SVG without its XML declaration: an element that HTML can hold inline.
std::string InlineSvg(const std::string& svg) {
  const size_t start = svg.find("<svg");
  return start == std::string::npos ? svg : svg.substr(start);
}

// The paper's Fig. 10 for one task: per arm whose runs recorded states, the density of obs_<x> against obs_<y>
// over every recorded step of all its seeds. One grid range for the task's arms, so that where each arm goes
// compares across maps (each map has its own colour scale).
void AddStateDensityFigures(const std::string& task, const std::vector<Group>& groups, const ReportOptions& options,
                            std::set<std::string>* taken, std::vector<Figure>* out) {
  constexpr int kCells = 64;
  struct Pooled {
    const Group* group;
    std::vector<double> x, y;
    size_t seeds = 0;
  };
  std::vector<Pooled> pooled;
  std::vector<double> all_x, all_y;
  for (const Group& g : groups) {
    if (g.task != task) continue;
    Pooled p{&g, {}, {}, 0};
    for (const Run* r : g.runs) {
      if (r->state_x.empty()) continue;
      ++p.seeds;
      p.x.insert(p.x.end(), r->state_x.begin(), r->state_x.end());
      p.y.insert(p.y.end(), r->state_y.begin(), r->state_y.end());
    }
    if (p.seeds == 0) continue;
    all_x.insert(all_x.end(), p.x.begin(), p.x.end());
    all_y.insert(all_y.end(), p.y.begin(), p.y.end());
    pooled.push_back(std::move(p));
  }
  if (pooled.empty()) return;
  double x_low, x_high, y_low, y_high;
  stats::DensityRange(all_x, stats::ScottBandwidth(all_x), &x_low, &x_high);
  stats::DensityRange(all_y, stats::ScottBandwidth(all_y), &y_low, &y_high);
  const std::string dims = "obs " + std::to_string(options.kde_x) + " vs obs " + std::to_string(options.kde_y);
  for (const Pooled& p : pooled) {
    const stats::DensityGrid grid = stats::Kde2d(p.x, p.y, stats::ScottBandwidth(p.x), stats::ScottBandwidth(p.y),
                                                 x_low, x_high, y_low, y_high, kCells, kCells);
    io::HeatMap map;
    const std::string label =
        p.group->algorithm + (p.group->counting != "PAPER_LITERAL" ? " [" + p.group->counting + "]" : "");
    map.title = task + ", " + label + ": visited states (" + dims + ")";
    map.x_label = "obs " + std::to_string(options.kde_x);
    map.y_label = "obs " + std::to_string(options.kde_y);
    map.value_label = "density";
    map.x_low = x_low, map.x_high = x_high, map.y_low = y_low, map.y_high = y_high;
    map.nx = map.ny = kCells;
    map.values = grid.density;
    out->push_back({map.title + ", " + std::to_string(p.x.size()) + " states from " + std::to_string(p.seeds) +
                        (p.seeds == 1 ? " seed" : " seeds"),
                    UniqueFileName("kde_" + FileNamePart(task) + "_" + FileNamePart(label), taken),
                    io::RenderHeatMapSvg(map)});
  }
}

// The statistics of one group (task, arm) over its seeds.
struct GroupStats {
  const Group* group = nullptr;
  std::vector<double> finals;     // per seed, in the group's order: the better of RL actor and best archive actor
  std::vector<double> rl_finals;  // per seed: the RL actor alone
  std::vector<uint64_t> seeds;
  double iqm = NAN;
  stats::Interval iqm_ci{NAN, NAN};
  double rl_iqm = NAN;
  double collapses = NAN;         // mean over seeds of the RL actor's collapse count
  double auc = NAN;               // mean over seeds of the mean return over all evaluations
  double total_env_steps = NAN, wall_seconds = NAN;  // means over seeds at the last row
  std::optional<RankSumResult> vs_baseline;  // final returns against the baseline arm's, same task
  std::string baseline;     // the baseline's name when there is one to test against
  bool is_baseline = false;
};

std::vector<GroupStats> ComputeStatistics(const std::vector<Group>& groups, const ReportOptions& options) {
  std::vector<GroupStats> out;
  for (const Group& g : groups) {
    GroupStats st;
    st.group = &g;
    std::vector<double> collapses, aucs;
    for (const Run* r : g.runs) {
      st.finals.push_back(BestReturn(r->curve.back()));
      st.rl_finals.push_back(r->curve.back().rl_return_mean);
      st.seeds.push_back(r->seed);
      std::vector<int64_t> steps;
      std::vector<double> rl, best;
      for (const io::CurveRow& row : r->curve) {
        steps.push_back(row.counted_steps);
        rl.push_back(row.rl_return_mean);
        best.push_back(BestReturn(row));
      }
      const int64_t from = static_cast<int64_t>(std::llround(options.collapse_from_fraction * r->budget));
      collapses.push_back(stats::CollapseCount(steps, rl, from));
      aucs.push_back(stats::AreaUnderCurve(best));
    }
    st.iqm = stats::InterquartileMean(st.finals);
    st.iqm_ci = stats::IqmBootstrapCi({st.finals}, options.bootstrap_replicates, 0.95, options.bootstrap_seed);
    st.rl_iqm = stats::InterquartileMean(st.rl_finals);
    st.collapses = Mean(collapses);
    st.auc = Mean(aucs);
    st.total_env_steps = Mean(FinalValues(g, [](const io::CurveRow& r) { return double(r.total_env_steps); }));
    st.wall_seconds = Mean(FinalValues(g, [](const io::CurveRow& r) { return r.wall_seconds; }));
    out.push_back(std::move(st));
  }
  // Each group against its task's baseline: the named arm, else (a sweep without one, or none named) the task's
  // first group.
  for (GroupStats& st : out) {
    const GroupStats* base = nullptr;
    for (const GroupStats& other : out) {
      if (other.group->task != st.group->task) continue;
      if (options.baseline.empty() ? base == nullptr : other.group->algorithm == options.baseline) base = &other;
    }
    if (base == &st) st.is_baseline = true;
    if (base == nullptr || base == &st) continue;
    st.baseline = base->group->algorithm;
    auto test = RankSumTest(st.finals, base->finals);
    if (test.ok()) st.vs_baseline = *test;
  }
  return out;
}

std::string JoinFinals(const GroupStats& st, const char* separator) {
  std::string text;
  for (size_t i = 0; i < st.finals.size(); ++i)
    text += (i ? separator : "") + Format("%.1f", st.finals[i]);
  return text;
}

std::string StatisticsMarkdown(const std::vector<GroupStats>& statistics, const ReportOptions& options) {
  std::string md = "\n## Statistics over seeds\n\n";
  md += "Final return as above (the last row's better of RL actor and best archive actor; TD3/DDPG: the RL actor). "
        "IQM: interquartile mean (mean of the middle half of the seeds, floor(n/4) cut from each end), with a 95 % "
        "percentile bootstrap CI (" + std::to_string(options.bootstrap_replicates) + " resamples of the seeds, "
        "seed " + std::to_string(options.bootstrap_seed) + "; Agarwal et al. 2021). p: two-sided Wilcoxon rank-sum "
        "test of the final returns against the baseline arm. Collapses: evaluations of the RL actor from " +
        Format("%.0f", 100 * options.collapse_from_fraction) + " % of the budget on that fell below half of the best "
        "evaluation before them, mean over seeds. AUC: mean return over all evaluations (the curve's average "
        "height), mean over seeds. Wall time: mean over seeds, minutes.\n\n";
  md += "| task | arm | seeds | final mean ± std | median | IQM [95 % CI] | per-seed finals | vs baseline: p | RL actor "
        "final IQM | collapses | AUC | total env steps | wall time (min) |\n";
  md += "|---|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|\n";
  for (const GroupStats& st : statistics) {
    const Group& g = *st.group;
    std::string p = st.is_baseline ? "(baseline)" : "n/a (no baseline runs)";
    if (st.vs_baseline) p = Format("%.3g", st.vs_baseline->p_value) + " vs " + st.baseline;
    else if (!st.baseline.empty()) p = "n/a";
    md += "| " + g.task + " | " + g.algorithm + " | " + std::to_string(g.runs.size()) + " | " + MeanStd(st.finals) +
          " | " + Format("%.1f", stats::Median(st.finals)) + " | " + Format("%.1f", st.iqm) + " [" +
          Format("%.1f", st.iqm_ci.low) + ", " + Format("%.1f", st.iqm_ci.high) + "] | " + JoinFinals(st, " / ") +
          " | " + p + " | " + Format("%.1f", st.rl_iqm) + " | " + Format("%.1f", st.collapses) + " | " +
          Format("%.1f", st.auc) + " | " + Format("%.0f", st.total_env_steps) + " | " +
          Format("%.1f", st.wall_seconds / 60) + " |\n";
  }
  return md;
}

// summary.csv: one row per task and arm; the columns of the statistics table, numbers in full.
std::string SummaryCsv(const std::vector<GroupStats>& statistics) {
  std::string csv =
      "task,arm,counting,seeds,final_mean,final_std,final_median,final_iqm,final_iqm_ci_low,final_iqm_ci_high,"
      "finals,baseline,p_vs_baseline,rl_final_mean,rl_final_iqm,collapses_mean,auc_mean,total_env_steps_mean,"
      "wall_seconds_mean\n";
  auto num = [](double v) { return std::isfinite(v) ? Format("%.17g", v) : std::string(); };
  // A label with a comma ("LCERL (no late start, no cluster)") is quoted, RFC 4180.
  auto text = [](const std::string& v) {
    if (v.find_first_of(",\"") == std::string::npos) return v;
    std::string quoted = "\"";
    for (char c : v) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
  };
  for (const GroupStats& st : statistics) {
    const Group& g = *st.group;
    std::string finals;
    for (size_t i = 0; i < st.finals.size(); ++i) finals += (i ? ";" : "") + Format("%.17g", st.finals[i]);
    csv += text(g.task) + "," + text(g.algorithm) + "," + g.counting + "," + std::to_string(g.runs.size()) + "," +
           num(Mean(st.finals)) + "," + num(SampleStd(st.finals)) + "," + num(stats::Median(st.finals)) + "," +
           num(st.iqm) + "," + num(st.iqm_ci.low) + "," + num(st.iqm_ci.high) + "," + finals + "," + text(st.baseline) +
           "," + (st.vs_baseline ? num(st.vs_baseline->p_value) : "") + "," + num(Mean(st.rl_finals)) + "," +
           num(st.rl_iqm) + "," + num(st.collapses) + "," + num(st.auc) + "," + num(st.total_env_steps) + "," +
           num(st.wall_seconds) + "\n";
  }
  return csv;
}

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

// report.html: the statistics table and every chart inline, one file a browser opens alone.
std::string HtmlReport(const std::vector<GroupStats>& statistics, const Figures& figures) {
  std::string html =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>lcerl report</title><style>"
      "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px solid #ccc;"
      "padding:4px 8px;text-align:right}td:nth-child(-n+2),th{text-align:left}</style></head><body>\n"
      "<h1>Results</h1>\n<p>See report.md for what each column means.</p>\n<table>\n<tr><th>task</th><th>arm</th>"
      "<th>seeds</th><th>final mean ± std</th><th>median</th><th>IQM [95 % CI]</th><th>per-seed finals</th>"
      "<th>p vs baseline</th><th>RL actor final IQM</th><th>collapses</th><th>AUC</th><th>total env steps</th>"
      "<th>wall time (min)</th></tr>\n";
  for (const GroupStats& st : statistics) {
    const Group& g = *st.group;
    html += "<tr><td>" + HtmlEscape(g.task) + "</td><td>" + HtmlEscape(g.algorithm) + "</td><td>" +
            std::to_string(g.runs.size()) + "</td><td>" + MeanStd(st.finals) + "</td><td>" +
            Format("%.1f", stats::Median(st.finals)) + "</td><td>" + Format("%.1f", st.iqm) + " [" +
            Format("%.1f", st.iqm_ci.low) + ", " + Format("%.1f", st.iqm_ci.high) + "]</td><td>" +
            JoinFinals(st, " / ") + "</td><td>" +
            (st.vs_baseline ? Format("%.3g", st.vs_baseline->p_value) + " vs " + HtmlEscape(st.baseline)
                            : std::string(st.is_baseline ? "(baseline)" : "n/a")) +
            "</td><td>" + Format("%.1f", st.rl_iqm) + "</td><td>" + Format("%.1f", st.collapses) + "</td><td>" +
            Format("%.1f", st.auc) + "</td><td>" + Format("%.0f", st.total_env_steps) + "</td><td>" +
            Format("%.1f", st.wall_seconds / 60) + "</td></tr>\n";
  }
  html += "</table>\n";
  for (const FigureSection& section : Sections(figures)) {
    if (section.figures->empty()) continue;
    html += std::string("<h2>") + section.heading + "</h2>\n<p>" + HtmlEscape(section.intro) + "</p>\n";
    for (const Figure& f : *section.figures)
      html += "<figure>" + InlineSvg(f.svg) + "<figcaption>" + HtmlEscape(f.caption) + " (" + HtmlEscape(f.file) +
              ")</figcaption></figure>\n";
  }
  return html + "</body></html>\n";
}

std::string MarkdownReport(const std::vector<Group>& groups, size_t run_count, const ReportOptions& options,
                           const std::vector<GroupStats>& statistics, const Figures& figures) {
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
    const std::vector<double> counted = FinalValues(g, [](const io::CurveRow& r) { return double(r.counted_steps); });
    const auto [fewest, most] = std::minmax_element(counted.begin(), counted.end());
    const std::string counted_cell =
        Format("%.0f", *fewest) + (*fewest == *most ? "" : "–" + Format("%.0f", *most));
    md += "| " + g.task + " | " + g.algorithm + " | " + g.counting + " | " + std::to_string(g.runs.size()) +
          " | " + counted_cell + " | " +
          MeanStd(FinalValues(g, [](const io::CurveRow& r) { return BestReturn(r); })) + " | " +
          MeanStd(FinalValues(g, [](const io::CurveRow& r) { return r.rl_return_mean; })) + " | " +
          Format("%.0f", Mean(FinalValues(g, [](const io::CurveRow& r) { return double(r.total_env_steps); }))) +
          " | " + Format("%.0f", Mean(FinalValues(g, [](const io::CurveRow& r) { return r.wall_seconds; }))) + " |\n";
  }

  md += StatisticsMarkdown(statistics, options);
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
      // With a baseline, every arm against it (not every pair).
      if (!options.baseline.empty() && groups[i].algorithm != options.baseline && groups[j].algorithm != options.baseline)
        continue;
      auto r = RankSumTest(FinalValues(groups[i], [](const io::CurveRow& c) { return BestReturn(c); }),
                           FinalValues(groups[j], [](const io::CurveRow& c) { return BestReturn(c); }));
      if (!r.ok()) continue;  // a non-finite final return; the table above shows it
      ++tests;
      md += "| " + groups[i].task + " | " + groups[i].algorithm + " | " + groups[j].algorithm + " | " +
            std::to_string(r->n1) + " | " + std::to_string(r->n2) + " | " + Format("%g", r->rank_sum) + " | " +
            Format("%g", r->u) + " | " + Format("%.4g", r->p_value) + " | " +
            (r->exact ? "exact" : "normal approximation") + " |\n";
    }
  if (tests == 0) md += "| (no task with two algorithms) | | | | | | | | |\n";

  for (const FigureSection& section : Sections(figures)) {
    if (section.figures->empty()) continue;
    md += "\n## " + std::string(section.heading) + "\n\n" + section.intro + "\n\n";
    for (const Figure& f : *section.figures) md += "![" + f.caption + "](" + f.file + ")\n\n";
  }
  return md;
}

}  // namespace

int RunReportCommand(int argc, char** argv) {
  ReportOptions options;
  options.out_dir = "report";
  int64_t replicates = options.bootstrap_replicates, bootstrap_seed = 0;
  ArgParser p(kProgram,
              "Results across runs and seeds: report.md (final returns; per task and arm mean, std, median, IQM\n"
              "with a 95 % bootstrap CI, per-seed finals, Wilcoxon rank-sum p against the baseline, collapse count,\n"
              "area under the curve, env steps and wall time; rank-sum tests), summary.csv, report.html, one SVG\n"
              "learning-curve chart per task and one fitness-per-generation SVG per LCERL run, written into --out.\n"
              "Each DIR is a run directory (config.pbtxt, curve.csv, optionally generations.jsonl), a directory\n"
              "holding run directories, or a sweep directory (`lcerl sweep`: its arms, in its order; unfinished\n"
              "runs left out).");
  p.AddString("out", &options.out_dir, "output directory");
  p.AddString("baseline", &options.baseline, "the arm (or algorithm) every other is tested against");
  p.AddInt("bootstrap-replicates", &replicates, "resamples for the IQM's confidence interval");
  p.AddInt("bootstrap-seed", &bootstrap_seed, "seed of the bootstrap's resampling");
  p.AddDouble("collapse-from", &options.collapse_from_fraction,
              "collapses are counted from this fraction of the budget on (0.2: the paper's late start)");
  bool no_fitness_charts = false;
  p.AddBool("no-fitness-charts", &no_fitness_charts, "leave out the per-run fitness charts (a study of many runs)");
  std::string kde_dims;
  p.AddString("kde-dims", &kde_dims, "I,J: a heat map of visited states (obs_I vs obs_J) per arm, from states.csv");
  std::string unused;  // declared for --help only: the directories are taken out of argv below
  p.AddPositional("DIR...", &unused, "run directories, or directories holding them", false);
  // ArgParser's positionals are fixed in number; the run directories are not, so they are taken out first.
  const std::set<std::string> valued = {"--out", "--baseline", "--bootstrap-replicates", "--bootstrap-seed",
                                        "--collapse-from", "--kde-dims"};
  std::vector<char*> flags = {argv[0], argv[1]};
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("-", 0) == 0) {
      flags.push_back(argv[i]);
      if (valued.count(arg) && i + 1 < argc) flags.push_back(argv[++i]);
    } else {
      options.dirs.push_back(arg);
    }
  }
  if (auto exit_code = ParseCommandLine(p, kProgram, static_cast<int>(flags.size()), flags.data(), 2)) return *exit_code;
  if (options.dirs.empty()) return UsageError(kProgram, Status::InvalidArgument("no run directory given"));
  if (replicates < 1) return UsageError(kProgram, Status::InvalidArgument("--bootstrap-replicates must be >= 1"));
  if (bootstrap_seed < 0) return UsageError(kProgram, Status::InvalidArgument("--bootstrap-seed must be >= 0"));
  if (!(options.collapse_from_fraction >= 0 && options.collapse_from_fraction <= 1))
    return UsageError(kProgram, Status::InvalidArgument("--collapse-from must be in [0, 1]"));
  if (!kde_dims.empty()) {
    int x = -1, y = -1, consumed = 0;
    if (std::sscanf(kde_dims.c_str(), "%d,%d%n", &x, &y, &consumed) != 2 || consumed != int(kde_dims.size()) ||
        x < 0 || y < 0 || x == y)
      return UsageError(kProgram, Status::InvalidArgument("--kde-dims " + kde_dims +
                                                          ": must be two different observation indices, I,J"));
    options.kde_x = x, options.kde_y = y;
  }
  options.fitness_charts = !no_fitness_charts;
  options.bootstrap_replicates = static_cast<int>(replicates);
  options.bootstrap_seed = static_cast<uint64_t>(bootstrap_seed);
  return RunReport(options);
}

int RunReport(const ReportOptions& options) {
  const std::vector<std::string>& dir_args = options.dirs;
  const std::string& out_dir = options.out_dir;
  std::vector<Run> runs;
  std::set<std::string> seen;
  size_t unfinished = 0;
  std::set<std::string> planned_arms;  // every arm of the sweeps given, finished runs or not
  for (const std::string& arg : dir_args) {
    auto dirs = FindRunDirs(arg);
    if (!dirs.ok()) return UsageError(kProgram, dirs.status());
    // A sweep directory: its runs are labelled by arm, in the plan's order, and only finished ones count.
    std::map<std::string, int> arm_order;
    if (fs::exists(arg + "/sweep.pbtxt")) {
      auto text = ReadTextFile(arg + "/sweep.pbtxt");
      sweep::SweepPlan plan;
      if (!text.ok() || !google::protobuf::TextFormat::ParseFromString(*text, &plan))
        return UsageError(kProgram, Status::InvalidArgument(arg + "/sweep.pbtxt: does not parse"));
      for (int k = 0; k < plan.arm_size(); ++k) {
        arm_order[plan.arm(k).name()] = k + 1;
        planned_arms.insert(plan.arm(k).name());
      }
    }
    for (const std::string& dir : *dirs) {
      if (!seen.insert(fs::weakly_canonical(dir).string()).second) continue;  // named twice
      auto run = LoadRun(dir);
      if (!run.ok() && !arm_order.empty()) {  // a sweep's run that has just started (no row yet): unfinished
        ++unfinished;
        continue;
      }
      if (!run.ok()) return UsageError(kProgram, run.status());
      if (!arm_order.empty()) {
        const std::string arm = fs::path(dir).parent_path().filename().string();
        auto it = arm_order.find(arm);
        if (it == arm_order.end()) continue;  // not one of the sweep's runs
        if (run->curve.back().counted_steps < run->budget) {
          ++unfinished;
          continue;
        }
        run->algorithm = arm;
        run->order = it->second;
      }
      // States only of runs the report keeps: a skipped run's file cannot fail it.
      if (options.kde_x >= 0)
        if (Status st = LoadStates(dir, options.kde_x, options.kde_y, &*run); !st.ok())
          return UsageError(kProgram, st);
      runs.push_back(std::move(*run));
    }
  }
  if (runs.empty()) return UsageError(kProgram, Status::NotFound("no finished run in " + dir_args.front()));

  // Sorted: task, then a sweep's arm order, then algorithm.
  std::map<std::tuple<std::string, int, std::string, std::string>, Group> by_key;
  for (const Run& r : runs) {
    Group& g = by_key[{r.task, r.order, r.algorithm, r.counting}];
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
  if (!options.baseline.empty() && !planned_arms.count(options.baseline) &&
      std::none_of(groups.begin(), groups.end(), [&](const Group& g) { return g.algorithm == options.baseline; })) {
    std::string names;
    for (const Group& g : groups) names += (names.empty() ? "" : ", ") + g.algorithm;
    return UsageError(kProgram, Status::InvalidArgument("--baseline " + options.baseline + ": no such arm or algorithm "
                                                        "among the runs (" + names + ")"));
  }

  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return std::fprintf(stderr, "%s: %s: cannot create: %s\n", kProgram, out_dir.c_str(), ec.message().c_str()), 1;
  std::set<std::string> tasks;
  for (const Group& g : groups) tasks.insert(g.task);
  Figures figures;
  for (const std::string& task : tasks) {
    io::LineChart chart;
    chart.title = task + ": evaluation return";
    chart.x_label = "counted steps";
    chart.y_label = "return";
    for (const Group& g : groups) {
      if (g.task != task) continue;
      chart.series.push_back(CurveSeries(g));
      if (g.counting != "PAPER_LITERAL") chart.series.back().label += " [" + g.counting + "]";
    }
    figures.curves.push_back({task, ChartFileName(task), io::RenderSvg(chart)});
    struct LearnerChart {
      StepSeries Run::*metric;
      const char* prefix;
      const char* title;
      const char* y_label;
      double band_floor;  // 0 for the loss, which is never negative
    };
    for (const LearnerChart& kind :
         {LearnerChart{&Run::mean_q, "mean_q_", "mean Q at each evaluation", "mean Q1(s, π(s)) (return units)",
                       -std::numeric_limits<double>::infinity()},
          LearnerChart{&Run::critic_loss, "critic_loss_", "critic loss at each evaluation",
                       "critic loss (sum of two critics' MSE)", 0.0}}) {
      io::LineChart learner_chart;
      learner_chart.title = task + ": " + kind.title;
      learner_chart.x_label = "counted steps";
      learner_chart.y_label = kind.y_label;
      learner_chart.band_floor = kind.band_floor;
      for (const Group& g : groups)
        if (g.task == task)
          if (std::optional<io::ChartSeries> series = SeedMeanSeries(g, kind.metric)) {
            learner_chart.series.push_back(std::move(*series));
            if (g.counting != "PAPER_LITERAL") learner_chart.series.back().label += " [" + g.counting + "]";
          }
      if (learner_chart.series.empty()) continue;
      figures.learner.push_back(
          {learner_chart.title, ChartFileName(task, kind.prefix), io::RenderSvg(learner_chart)});
    }
  }
  for (const std::string& task : tasks) {
    io::LineChart chart;
    chart.title = task + ": cumulative cost over the test days";
    chart.x_label = "test day";
    chart.y_label = "cumulative cost (k$)";
    chart.integer_x = true;
    for (const Group& g : groups)
      if (g.task == task)
        if (std::optional<io::ChartSeries> series = SeedMeanSeries(g, &Run::memg_cumulative_cost)) {
          chart.series.push_back(std::move(*series));
          if (g.counting != "PAPER_LITERAL") chart.series.back().label += " [" + g.counting + "]";
        }
    if (!chart.series.empty())
      figures.memg.push_back({chart.title, ChartFileName(task, "test_cost_"), io::RenderSvg(chart)});
  }
  std::set<std::string> taken;
  if (options.kde_x >= 0)
    for (const std::string& task : tasks) AddStateDensityFigures(task, groups, options, &taken, &figures.states);
  for (const Group& g : groups)  // in table order: task, then algorithm
    for (const Run* r : g.runs)
      if (options.fitness_charts && !r->generations.empty())
        figures.fitness.push_back({r->task + ", " + r->algorithm + ", seed " + std::to_string(r->seed) + " (" +
                                       r->dir + ")",
                                   FitnessChartFileName(*r, &taken), io::RenderSvg(FitnessChart(*r))});
  for (const std::vector<Figure>* list :
       {&figures.curves, &figures.learner, &figures.memg, &figures.fitness, &figures.states})
    for (const Figure& f : *list)
      if (Status s = WriteFile(out_dir + "/" + f.file, f.svg); !s.ok())
        return std::fprintf(stderr, "%s: %s\n", kProgram, s.ToString().c_str()), 1;
  const std::vector<GroupStats> statistics = ComputeStatistics(groups, options);
  std::string md = MarkdownReport(groups, runs.size(), options, statistics, figures);
  if (unfinished > 0)
    md += "(" + std::to_string(unfinished) + " unfinished run(s) of the sweep left out.)\n";
  for (auto [file, text] : {std::pair{"/report.md", md}, std::pair{"/summary.csv", SummaryCsv(statistics)},
                            std::pair{"/report.html", HtmlReport(statistics, figures)}})
    if (Status s = WriteFile(out_dir + file, text); !s.ok())
      return std::fprintf(stderr, "%s: %s\n", kProgram, s.ToString().c_str()), 1;
  if (options.print_markdown) std::printf("%s", md.c_str());
  std::fprintf(stderr,
               "%s: %zu runs; wrote %s/report.md, %zu learning-curve, %zu critic, %zu test-cost, %zu visited-state "
               "and %zu fitness chart(s)\n",
               kProgram, runs.size(), out_dir.c_str(), figures.curves.size(), figures.learner.size(),
               figures.memg.size(), figures.states.size(), figures.fitness.size());
  return 0;
}

}  // namespace lcerl
