#include "ambsynth/engine/sweep.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <thread>

#include "ambsynth/core/errors.h"
#include "ambsynth/core/files.h"
#include "ambsynth/core/provenance.h"
#include "ambsynth/core/units.h"
#include "ambsynth/engine/executor.h"
#include "ambsynth/engine/fit.h"
#include "ambsynth/engine/optimize.h"
#include "ambsynth/engine/progress.h"
#include "ambsynth/engine/sobol.h"
#include "ambsynth/magnetics/actuator.h"
#include "ambsynth/magnetics/bearing.h"
#include "ambsynth/report/run_output.h"  // SummaryHeader
#include "ambsynth/report/sweep_output.h"
#include "ambsynth/study/config_reader.h"
#include "ambsynth/study/result_store.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"

// Sweeps and optimisations run every evaluation with single-threaded BLAS:
// OpenBLAS's own threads oversubscribe the cores when several evaluations run
// at once (measured: --jobs 2 was 2x slower than --jobs 1 on 2 cores), and its
// multi-threaded reductions round differently from the single-threaded ones
// (last digits), so one fixed thread count keeps the stored rows identical for
// any --jobs.
extern "C" void openblas_set_num_threads(int);

namespace ambsynth {

namespace fs = std::filesystem;

namespace {

// What summary.json records of a run's inputs besides the study file: the
// command line's overrides and each variable's name and the dotted paths it
// sets, so that `compare` puts a swept value beside the same path set by a
// single run's --set.
void RecordRunInputs(nlohmann::json& j, const std::vector<SweepVariable>& variables,
                     const SweepOptions& options) {
  j["overrides"] = options.overrides;
  nlohmann::json vars = nlohmann::json::array();
  for (const auto& v : variables) vars.push_back({{"name", v.name}, {"paths", v.paths}});
  j["variables"] = vars;
}

}  // namespace

namespace {

std::atomic<bool> g_stop{false};

// Deterministic uniform [0, 1) from a 64-bit generator (same on every platform).
struct Rng {
  std::uint64_t s;
  explicit Rng(std::uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 0x1234567ull) {}
  std::uint64_t Next() {  // splitmix64
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double Uniform() { return static_cast<double>(Next() >> 11) * (1.0 / 9007199254740992.0); }
};

std::string Iso(std::chrono::system_clock::time_point t) {
  return UtcIso(std::chrono::system_clock::to_time_t(t));
}

std::string Num(double v) { return SweepNumber(v); }

// Per-speed stability (for stability_map.csv) and, for one-variable sweeps,
// the closed-loop eigenvalues in the band (root_locus.csv).
nlohmann::json Details(const RunResults& res, bool eigenvalues) {
  nlohmann::json d = nlohmann::json::object();
  if (!res.stability.empty()) {
    nlohmann::json st = nlohmann::json::array();
    for (size_t i = 0; i < res.stability.size(); ++i) {
      const auto& s = res.stability[i];
      st.push_back({RadPerSecToRpm(res.closed_loop_speeds[i]), s.spectral_abscissa,
                    s.min_damping_ratio, s.stable ? 1 : 0, s.close_calls});
    }
    d["stability"] = st;
  }
  if (res.closed_loop_counted) {
    // The evidence of the counted verdicts (analysis/stability_count.h).
    nlohmann::json c = {{"counts", res.counts.counts},
                        {"escalated", res.counts.escalated},
                        {"refined", res.counts.refined},
                        {"full_model", res.counts.full_model},
                        {"close_calls", res.counts.close_calls},
                        {"points", res.counts.points},
                        {"ports", res.counts.ports}};
    if (!res.counts.reasons.empty()) c["reasons"] = res.counts.reasons;
    d["counted"] = c;
  }
  if (eigenvalues && !res.closed_campbell.points.empty()) {
    nlohmann::json ev = nlohmann::json::array();
    for (const auto& p : res.closed_campbell.points) {
      int k = 0;
      for (const auto& m : p.modes)
        ev.push_back({RadPerSecToRpm(p.speed), m.lambda.real(), m.lambda.imag(), ++k});
    }
    d["eigenvalues"] = ev;
  }
  return d;
}

// The store's rows of the run, with evaluations.csv, stability_map.csv and
// root_locus.csv written from them (complete or not).
std::vector<StoredEvaluation> WriteTables(const ResultStore& store, const std::string& run_id,
                                          const std::vector<SweepVariable>& variables,
                                          const std::string& dir) {
  auto rows = store.Rows(run_id);
  WriteSweepTables(rows, variables, dir);
  return rows;
}

// Each bearing's Ks in `study` (the basis stiffness of verdict: count).
std::vector<double> BearingKs(const Study& study) {
  std::vector<double> out;
  for (const BearingSpec& b : study.bearings) out.push_back(Actuator(b.actuator).Ks());
  return out;
}

// One evaluation: the candidate's values at its variables' paths, then parse,
// run and publish metrics. Fills `row` (params, metrics, details, status,
// message, timings); returns the metrics (empty when the evaluation failed).
std::map<std::string, double> Evaluate(const ConfigNode& root, const std::string& study_file,
                                       const std::vector<SweepVariable>& vars,
                                       const std::vector<double>& x, bool eigenvalues,
                                       const std::vector<double>& basis_ks, AnalysisCache* cache,
                                       StoredEvaluation* row) {
  const auto t0 = std::chrono::system_clock::now();
  const auto s0 = std::chrono::steady_clock::now();
  nlohmann::json params = nlohmann::json::object();
  for (size_t v = 0; v < vars.size(); ++v) params[vars[v].name] = x[v];
  row->params = params.dump();
  std::map<std::string, double> metrics;
  try {
    ConfigNode tree = root;
    for (size_t v = 0; v < vars.size(); ++v)
      for (const auto& p : vars[v].paths)
        ApplyOverride(&tree, p, Num(x[v]), OverrideSource::kEngine);
    Study st = ParseStudy(tree, study_file);
    st.sweep.enabled = false;
    st.optimize.enabled = false;
    st.fit.enabled = false;
    // A one-variable sweep writes the root locus: eigenvalues, not counts.
    st.closed_loop.evaluation = !eigenvalues;
    // verdict: count: one basis for every actuator geometry (the base study's Ks).
    if (st.closed_loop.count && basis_ks.size() == st.bearings.size())
      st.closed_loop.basis_ks = basis_ks;
    const RunResults res = RunAnalyses(st, cache);
    metrics = Metrics(st, res);
    nlohmann::json mj = nlohmann::json::object();
    for (const auto& [name, value] : metrics)
      mj[name] = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
    row->metrics = mj.dump();
    row->details = Details(res, eigenvalues).dump();
    row->status = EvaluationStatus::kOk;
  } catch (const InputError& e) {
    row->metrics = "{}";
    row->status = EvaluationStatus::kFailed;
    row->message = e.message();
    metrics.clear();
  } catch (const std::exception& e) {
    row->metrics = "{}";
    row->status = EvaluationStatus::kFailed;
    row->message = e.what();
    metrics.clear();
  }
  row->started = Iso(t0);
  row->finished = Iso(std::chrono::system_clock::now());
  row->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
  return metrics;
}

// Every variable's paths must resolve and give a valid study with the value
// values[value_index] (errors at the variable). Returns the variables with
// the dimension each is read in (SweepVariable::dimension), learnt from the
// parse; a variable whose bounds carry a unit must match it, so that
// `from: 0.2 ms` on a gap is refused at load rather than read as 0.2 mm.
std::vector<SweepVariable> CheckVariables(const ConfigNode& root, const std::string& study_file,
                                          const std::vector<SweepVariable>& vars,
                                          size_t value_index, const char* what) {
  std::vector<SweepVariable> out = vars;
  for (auto& var : out) {
    bool first = true;
    for (const auto& p : var.paths) {
      ConfigNode copy = root;
      const OverrideReads reads;
      try {
        ApplyOverride(&copy, p, Num(var.values.at(value_index)), OverrideSource::kEngine);
        ParseStudy(copy, study_file);
      } catch (const InputError& e) {
        throw InputError(
            var.mark,
            fmt::format("{} variable '{}': path '{}': {}", what, var.name, p, e.message()), "path",
            p);
      }
      Dimension d = dim::None();
      for (const OverrideRead& r : reads.reads())
        if (!r.user && r.path == p) d = r.dimension;
      if (first) {
        var.dimension = d;
        first = false;
      } else if (d != var.dimension) {
        throw InputError(var.mark,
                         fmt::format("{} variable '{}': its paths are read as different "
                                     "quantities ({} is {}, {} is {})",
                                     what, var.name, var.paths.front(),
                                     DimensionName(var.dimension), p, DimensionName(d)),
                         "path", p);
      }
      if (var.unit && *var.unit != d)
        throw InputError(var.mark,
                         fmt::format("{} variable '{}': its bounds are written as {}, but path "
                                     "'{}' is {}",
                                     what, var.name, DimensionName(*var.unit), p, DimensionName(d)),
                         "path", p);
    }
  }
  return out;
}

// The study as dotted path -> scalar text (sequence elements by their `name`
// when they have one, else by index): the fingerprint a resume compares, in a
// form that names what changed.
void FlattenTree(const ConfigNode& n, const std::string& path, nlohmann::json* out) {
  const std::string at = path.empty() ? std::string("(root)") : path;
  const std::string pre = path.empty() ? std::string() : path + ".";
  switch (n.kind()) {
    case ConfigNode::Kind::kNull:
      (*out)[at] = "~";
      break;
    case ConfigNode::Kind::kScalar:
      (*out)[at] = n.scalar();
      break;
    case ConfigNode::Kind::kMap:
      if (n.entries().empty()) (*out)[at] = "{}";
      for (const auto& [k, v] : n.entries()) FlattenTree(v, pre + k, out);
      break;
    case ConfigNode::Kind::kSeq: {
      if (n.items().empty()) (*out)[at] = "[]";
      std::set<std::string> names;
      for (const auto& item : n.items()) {
        const ConfigNode* nm = item.IsMap() ? item.Find("name") : nullptr;
        if (nm && nm->IsScalar()) names.insert(nm->scalar());
      }
      const bool by_name = names.size() == n.items().size();
      for (size_t i = 0; i < n.items().size(); ++i) {
        const ConfigNode& item = n.items()[i];
        FlattenTree(item, pre + (by_name ? item.Find("name")->scalar() : std::to_string(i)), out);
      }
      break;
    }
  }
}

std::string Quoted(const nlohmann::json& v) {
  std::string s = v.get<std::string>();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return "'" + s + "'";
}

// A run directory owned by this process: the directory rule (README "Output
// directories"), the lock, the marker, the store and its run id.
class RunDirectory {
 public:
  RunDirectory(const std::string& out, bool resume, const ConfigNode& root,
               const std::string& study, const std::string& study_file) {
    dir_ = NormaliseOutDir(out);
    const fs::path d(dir_);
    std::error_code ec;
    if (ContainsCurrentDirectory(dir_))
      Refuse("is the current directory or one of its parents; name a new directory for the run");
    const bool existed = fs::exists(d, ec);
    if (existed && !fs::is_directory(d, ec))
      Refuse("is a file (--out names a directory); the file was not touched");
    if (existed && !resume && !fs::is_empty(d, ec))
      Refuse("exists; add --resume to continue the run stored there, or choose a new directory");
    if (existed && resume && !fs::is_empty(d, ec)) {
      const fs::path db = d / "store.sqlite";
      if (!fs::exists(db, ec))
        Refuse(
            "holds no sweep, optimisation or fit store (store.sqlite): not a run directory "
            "to resume");
      if (!fs::is_regular_file(db, ec)) Refuse("store.sqlite is not a file");
    }
    if (!existed && resume)
      spdlog::info("--resume: {} does not exist; starting the run there", dir_);
    fs::create_directories(d, ec);
    if (ec) Refuse("cannot be created: " + ec.message());
    Lock();
    if (!resume) {  // another process may have started here between the check and the lock
      for (const auto& e : fs::directory_iterator(d))
        if (e.path().filename() != ".lock")
          Refuse("was filled by another process meanwhile; choose a new directory");
    }
    RemoveStaleTemporaries(dir_, "", "tmp");
    if (!fs::exists(d / kRunMarker)) {
      std::ofstream(d / kRunMarker) << R"({"kind": "sweep"})" << '\n';
    }
    try {
      store_ = std::make_unique<ResultStore>((d / "store.sqlite").string());
      store_->Meta("run_id");  // a damaged file fails here
    } catch (const std::exception& e) {
      Refuse(fmt::format("the result store store.sqlite cannot be used ({}); nothing was changed",
                         e.what()));
    }
    nlohmann::json tree = nlohmann::json::object();
    FlattenTree(root, "", &tree);
    run_id_ = store_->Meta("run_id");
    if (run_id_.empty()) {
      run_id_ = d.filename().string();
      store_->SetMeta("run_id", run_id_);
      store_->SetMeta("study", study);
      store_->SetMeta("study_file", study_file);
      store_->SetMeta("study_tree", tree.dump());
      return;
    }
    if (store_->Meta("study") != study)
      Refuse(fmt::format("--resume: the store belongs to study '{}', not '{}'",
                         store_->Meta("study"), study));
    const std::string stored_text = store_->Meta("study_tree");
    if (stored_text.empty()) {
      spdlog::warn(
          "--resume: the store in {} predates study fingerprints; the study cannot be "
          "checked against it (it is recorded now)",
          dir_);
      store_->SetMeta("study_tree", tree.dump());
      return;
    }
    const nlohmann::json stored = nlohmann::json::parse(stored_text);
    std::vector<std::string> changes;
    for (const auto& [k, v] : stored.items()) {
      if (!tree.contains(k))
        changes.push_back(fmt::format("{}: stored {}, now absent", k, Quoted(v)));
      else if (tree[k] != v)
        changes.push_back(fmt::format("{}: stored {}, now {}", k, Quoted(v), Quoted(tree[k])));
    }
    for (const auto& [k, v] : tree.items())
      if (!stored.contains(k))
        changes.push_back(fmt::format("{}: not stored, now {}", k, Quoted(v)));
    if (!changes.empty()) {
      std::string list;
      for (size_t i = 0; i < changes.size() && i < 5; ++i) list += "\n  " + changes[i];
      if (changes.size() > 5) list += fmt::format("\n  ... and {} more", changes.size() - 5);
      Refuse(
          fmt::format("--resume: the study differs from the one stored there ({} change{}):{}\n"
                      "a resume continues the same study (with the same --set); run a changed "
                      "study in a new directory",
                      changes.size(), changes.size() > 1 ? "s" : "", list));
    }
  }
  ~RunDirectory() {
    store_.reset();
    if (lock_fd_ >= 0) close(lock_fd_);  // releases the lock
  }
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  ResultStore& store() { return *store_; }
  const std::string& run_id() const { return run_id_; }

 private:
  [[noreturn]] void Refuse(const std::string& why) const {
    throw InputError(SourceMark{"<command line>", 0, 0}, fmt::format("--out {}: {}", dir_, why),
                     "--out", dir_);
  }

  // DIR/.lock, held (flock) while this process runs; released by the kernel
  // when it exits however it exits, so a killed run never leaves it taken.
  void Lock() {
    const std::string path = (fs::path(dir_) / ".lock").string();
    lock_fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock_fd_ < 0) Refuse("cannot create the lock file .lock");
    if (flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
      char buf[32] = {0};
      const ssize_t n = pread(lock_fd_, buf, sizeof(buf) - 1, 0);
      std::string pid = n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string("?");
      while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
      close(lock_fd_);
      lock_fd_ = -1;
      Refuse(
          fmt::format("is in use by another ambsynth process (pid {}); one process runs a run "
                      "directory at a time",
                      pid));
    }
    const std::string me = std::to_string(static_cast<long>(getpid())) + "\n";
    if (ftruncate(lock_fd_, 0) != 0 || pwrite(lock_fd_, me.data(), me.size(), 0) < 0)
      spdlog::warn("cannot record the pid in {}", path);
  }

  std::string dir_;
  int lock_fd_ = -1;
  std::unique_ptr<ResultStore> store_;
  std::string run_id_;
};

}  // namespace

void RequestSweepStop() { g_stop.store(true); }

namespace {

// A stop request applies to the run in progress: cleared when the run returns
// (normally or by an exception), so that the next run in the process starts
// afresh.
struct StopScope {
  StopScope() = default;
  StopScope(const StopScope&) = delete;
  StopScope& operator=(const StopScope&) = delete;
  ~StopScope() { g_stop.store(false); }
};

}  // namespace

std::vector<std::vector<double>> SweepCandidates(const SweepSpec& spec) {
  std::vector<std::vector<double>> out;
  const size_t nv = spec.variables.size();
  if (spec.method == SweepMethod::kList) return spec.list;
  if (spec.method == SweepMethod::kGrid) {
    std::vector<size_t> idx(nv, 0);
    while (true) {
      std::vector<double> c(nv);
      for (size_t v = 0; v < nv; ++v) c[v] = spec.variables[v].values[idx[v]];
      out.push_back(c);
      size_t v = nv;
      while (v-- > 0) {
        if (++idx[v] < spec.variables[v].values.size()) break;
        idx[v] = 0;
        if (v == 0) return out;
      }
      if (nv == 0) return out;
    }
  }
  const auto map = [&](size_t v, double t) {
    const SweepVariable& var = spec.variables[v];
    const double lo = var.values[0], hi = var.values[1];
    double x = var.log_scale ? lo * std::pow(hi / lo, t) : lo + t * (hi - lo);
    return var.integer ? std::round(x) : x;
  };
  if (spec.method == SweepMethod::kSobol) {  // engine/sobol.h; seed 0: the plain sequence
    const auto pts =
        SobolPoints(spec.samples, static_cast<int>(nv), static_cast<std::uint64_t>(spec.seed));
    for (const auto& p : pts) {
      std::vector<double> c(nv);
      for (size_t v = 0; v < nv; ++v) c[v] = map(v, p[v]);
      out.push_back(c);
    }
    return out;
  }
  // Latin hypercube: each variable's range cut into `samples` strata, one point
  // per stratum (uniform inside it), strata permuted per variable (Fisher-Yates).
  const int n = spec.samples;
  Rng rng(static_cast<std::uint64_t>(spec.seed));
  out.assign(n, std::vector<double>(nv));
  for (size_t v = 0; v < nv; ++v) {
    std::vector<int> perm(n);
    for (int i = 0; i < n; ++i) perm[i] = i;
    for (int i = n - 1; i > 0; --i)
      std::swap(perm[i], perm[rng.Next() % static_cast<std::uint64_t>(i + 1)]);
    for (int i = 0; i < n; ++i) out[i][v] = map(v, (perm[i] + rng.Uniform()) / n);
  }
  return out;
}

namespace {}  // namespace

void CheckVariablesOfStudy(const ConfigNode& root, const std::string& study_file) {
  const Study st = ParseStudy(root, study_file);
  if (st.sweep.enabled) CheckVariables(root, study_file, st.sweep.variables, 0, "sweep");
  if (st.optimize.enabled) CheckVariables(root, study_file, st.optimize.variables, 2, "optimize");
  if (st.fit.enabled) CheckVariables(root, study_file, st.fit.variables, 2, "fit");
}

SweepSummary RunSweep(const ConfigNode& root, const std::string& study_file, const std::string& dir,
                      const SweepOptions& opt) {
  const StopScope stop_scope;
  const std::string started = UtcNowIso();  // of this run (a resumed one: of the resume)
  const Study base = ParseStudy(root, study_file);
  if (!base.sweep.enabled) throw std::logic_error("RunSweep: the study has no sweep");
  const SweepSpec& spec = base.sweep;
  const auto candidates = SweepCandidates(spec);
  CheckVariables(root, study_file, spec.variables, 0, "sweep");
  RunDirectory run_dir(dir, opt.resume, root, base.name, study_file);
  ResultStore& store = run_dir.store();
  const std::string run_id = run_dir.run_id();
  const std::set<int> done = store.Completed(run_id);
  SweepSummary sum;
  sum.total = static_cast<int>(candidates.size());
  sum.skipped = static_cast<int>(done.size());
  std::vector<int> todo;
  for (int i = 0; i < sum.total; ++i)
    if (!done.count(i)) todo.push_back(i);
  if (!todo.empty())
    spdlog::info("sweep '{}': {} evaluations ({} already in the store), {} job(s)", base.name,
                 sum.total, sum.skipped, opt.jobs);

  const auto cache = opt.cache ? std::make_unique<AnalysisCache>() : nullptr;
  const std::vector<double> basis_ks = BearingKs(base);
  Progress progress(fmt::format("sweep '{}'", base.name), static_cast<int>(todo.size()), stderr,
                    isatty(fileno(stderr)) != 0);
  std::atomic<int> ok{0}, failed{0}, finished{0};
  ThreadExecutor threads(opt.jobs);
  Executor& executor = opt.executor ? *opt.executor : threads;
  openblas_set_num_threads(1);
  const auto evaluate = [&](int id, int worker) {
    StoredEvaluation row;
    row.eval_id = id;
    row.worker = worker;
    Evaluate(root, study_file, spec.variables, candidates[id], spec.variables.size() == 1, basis_ks,
             cache.get(), &row);
    return row;
  };
  const auto commit = [&](const StoredEvaluation& row) {
    ++(row.ok() ? ok : failed);
    store.Insert(run_id, row);  // a store failure stops the sweep (rethrown by Run)
    ++finished;
    progress.Done(!row.ok());
  };
  try {
    executor.Run(todo, evaluate, commit, [] { return g_stop.load(); });
  } catch (...) {
    progress.Finish();
    throw;
  }
  progress.Finish();
  sum.ok = ok;
  sum.failed = failed;
  sum.interrupted = g_stop.load() && finished < static_cast<int>(todo.size());

  const auto rows = WriteTables(store, run_id, spec.variables, dir);
  nlohmann::json j = SummaryHeader(base.name, run_id, study_file, started);
  RecordRunInputs(j, spec.variables, opt);
  j["sweep"] = {
      {"method", ToString(spec.method)},
      {"evaluations", sum.total},
      {"stored", rows.size()},
      {"ok", std::count_if(rows.begin(), rows.end(), [](const auto& r) { return r.ok(); })},
      {"failed", std::count_if(rows.begin(), rows.end(), [](const auto& r) { return !r.ok(); })},
      {"complete", rows.size() == candidates.size()}};
  WriteSweepSummary(j, dir);
  return sum;
}

namespace {

// Evaluations of a sequential search (optimisation, fit) with the store:
// evaluation ids in call order; a stored row with the same id and parameters
// is replayed instead of evaluated (so --resume continues a deterministic
// search); a point seen before in this run is not evaluated again and takes no
// new id (the map fills in evaluation order, so a resumed run makes the same
// choices). Integer variables are rounded before anything else.
class SequentialEvaluator {
 public:
  SequentialEvaluator(const ConfigNode& root, const std::string& study_file,
                      const std::vector<SweepVariable>& vars, ResultStore* store,
                      const std::string& run_id, bool use_cache, Progress* progress,
                      SweepSummary* sum)
      : root_(root),
        study_file_(study_file),
        vars_(vars),
        store_(store),
        run_id_(run_id),
        cache_(use_cache ? std::make_unique<AnalysisCache>() : nullptr),
        progress_(progress),
        sum_(sum),
        basis_ks_(BearingKs(ParseStudy(root, study_file))) {
    for (auto& r : store->Rows(run_id)) stored_[r.eval_id] = r;
  }
  size_t stored() const { return stored_.size(); }

  /// Metrics of x (empty when the evaluation failed); `ok` set accordingly.
  /// After a stop request nothing new is evaluated: the call returns empty
  /// metrics with `ok` false and stopped() becomes true (replays and points
  /// seen before still answer), so the optimiser ends by its own mechanism.
  const std::map<std::string, double>& operator()(const std::vector<double>& x_raw, bool* ok) {
    if (!(x_raw == memo_x_)) Eval(x_raw);
    *ok = memo_ok_;
    return memo_m_;
  }
  void Forget() { memo_x_.clear(); }  // the next call looks x up again
  bool stopped() const { return stopped_; }

 private:
  void Eval(const std::vector<double>& x_raw) {
    std::vector<double> x = x_raw;
    for (size_t v = 0; v < x.size(); ++v)
      if (vars_[v].integer) x[v] = std::round(x[v]);
    nlohmann::json params = nlohmann::json::object();
    for (size_t v = 0; v < vars_.size(); ++v) params[vars_[v].name] = x[v];
    const std::string key = params.dump();
    memo_x_ = x_raw;
    if (auto s = seen_.find(key); s != seen_.end()) {
      memo_ok_ = s->second.first;
      memo_m_ = s->second.second;
      return;
    }
    const int id = next_id_++;
    memo_m_.clear();
    auto it = stored_.find(id);
    if (it != stored_.end() && it->second.params == key) {  // replay
      memo_ok_ = it->second.ok();
      const nlohmann::json stored_metrics = nlohmann::json::parse(it->second.metrics);
      for (const auto& [k, v] : stored_metrics.items())
        if (!v.is_null()) memo_m_[k] = v.get<double>();
      ++sum_->skipped;
    } else {
      if (g_stop.load()) {
        stopped_ = true;
        memo_ok_ = false;
        memo_x_.clear();  // not memoised: the point was not evaluated
        --next_id_;       // its id is the next run's (a resume evaluates it)
        return;
      }
      StoredEvaluation row;
      row.eval_id = id;
      row.worker = 0;
      memo_m_ = Evaluate(root_, study_file_, vars_, x, false, basis_ks_, cache_.get(), &row);
      memo_ok_ = row.ok();
      ++(memo_ok_ ? sum_->ok : sum_->failed);
      store_->Insert(run_id_, row);
      progress_->Done(!memo_ok_);
    }
    seen_[key] = {memo_ok_, memo_m_};
  }

  const ConfigNode& root_;
  const std::string& study_file_;
  const std::vector<SweepVariable>& vars_;
  ResultStore* store_;
  const std::string run_id_;
  std::unique_ptr<AnalysisCache> cache_;
  Progress* progress_;
  SweepSummary* sum_;
  std::vector<double> basis_ks_;  // the base study's Ks (verdict: count basis)
  std::map<int, StoredEvaluation> stored_;
  std::map<std::string, std::pair<bool, std::map<std::string, double>>> seen_;
  int next_id_ = 0;
  std::vector<double> memo_x_;
  std::map<std::string, double> memo_m_;
  bool memo_ok_ = false;
  bool stopped_ = false;
};

bool StopRequested() { return g_stop.load(); }

// best_overrides.txt (report/sweep_output.h) is the optimum as --set
// overrides of the study, so that `ambsynth run STUDY --single --set-file
// best_overrides.txt` re-runs the design alone (at other resolutions with more
// --set).

}  // namespace

SweepSummary RunOptimization(const ConfigNode& root, const std::string& study_file,
                             const std::string& dir, const SweepOptions& opt) {
  const StopScope stop_scope;
  const std::string started = UtcNowIso();  // of this run (a resumed one: of the resume)
  const Study base = ParseStudy(root, study_file);
  if (!base.optimize.enabled)
    throw std::logic_error("RunOptimization: the study has no optimize block");
  const OptimizeSpec& spec = base.optimize;
  const std::vector<SweepVariable> checked =
      CheckVariables(root, study_file, spec.variables, 2, "optimize");
  RunDirectory run_dir(dir, opt.resume, root, base.name, study_file);
  ResultStore& store = run_dir.store();
  const std::string run_id = run_dir.run_id();
  // Stages: one optimisation, or one per epsilon of the Pareto sweep.
  std::vector<double> epsilons;
  if (spec.pareto.enabled) epsilons = spec.pareto.values;
  const size_t stages = std::max<size_t>(1, epsilons.size());
  SweepSummary sum;
  // At most max_evaluations per stage (an optimiser may stop earlier; replayed
  // rows do not count).
  Progress progress(fmt::format("optimize '{}'", base.name),
                    std::max(0, static_cast<int>(stages) * spec.multistart * spec.max_evaluations -
                                    static_cast<int>(store.Rows(run_id).size())),  // <= 1e6
                    stderr, isatty(fileno(stderr)) != 0);
  SequentialEvaluator evaluate(root, study_file, spec.variables, &store, run_id, opt.cache,
                               &progress, &sum);
  bool memo_ok = false;
  const MetricMap* memo = nullptr;
  const OptimizationGoal& goal = spec.goal;  // objective and feasibility: study/optimization_goal.h
  OptimizerOptions oo;
  oo.algorithm = spec.algorithm;
  oo.polish = spec.polish;
  oo.max_evaluations = spec.max_evaluations;
  oo.seed = spec.seed;
  oo.initial_step = spec.initial_step;
  oo.multistart = spec.multistart;
  oo.constraint_tolerance = kConstraintTolerance;
  openblas_set_num_threads(1);
  spdlog::info("optimize '{}': {} with {} variable(s), at most {} evaluations{}", base.name,
               ToString(spec.algorithm), spec.variables.size(), spec.max_evaluations,
               spec.pareto.enabled
                   ? fmt::format(" for each of {} epsilons of {}", stages, spec.pareto.metric)
                   : "");
  // The extra bound of a Pareto stage: the metric <= epsilon.
  const auto epsilon_bound = [&](double eps) {
    MetricBound b;
    b.metric = spec.pareto.metric;
    b.has_max = true;
    b.max = eps;
    return std::vector<MetricBound>{b};
  };
  std::string message;
  for (size_t stage = 0; stage < stages && !sum.interrupted; ++stage) {
    std::vector<MetricBound> stage_bounds = goal.constraints;
    if (spec.pareto.enabled) stage_bounds.push_back(epsilon_bound(epsilons[stage]).front());
    OptimizationProblem prob;
    for (const auto& v : spec.variables) {
      prob.lower.push_back(v.values[0]);
      prob.upper.push_back(v.values[1]);
      prob.x0.push_back(v.values[2]);
    }
    prob.objective = [&](const std::vector<double>& x) {
      memo = &evaluate(x, &memo_ok);
      const double f = goal.Minimised(*memo);
      return !memo_ok || !std::isfinite(f) ? 1e30 : f;
    };
    for (const auto& b : stage_bounds)
      for (bool lower : {true, false}) {
        if ((lower && !b.has_min) || (!lower && !b.has_max)) continue;
        prob.constraints.push_back([&, b, lower](const std::vector<double>& x) {
          memo = &evaluate(x, &memo_ok);
          return memo_ok ? b.Value(*memo, lower) : 1.0;
        });
      }
    prob.stop_requested = StopRequested;
    evaluate.Forget();  // a new stage starts from x0 (seen before: not evaluated again)
    const OptimizationResult res = Optimize(prob, oo);
    message = res.message;
    sum.interrupted = res.stopped || evaluate.stopped();
  }
  progress.Finish();
  const auto rows = WriteTables(store, run_id, spec.variables, dir);
  sum.total = static_cast<int>(rows.size());
  // Best feasible stored evaluation under the goal and `extra` bounds (every
  // stored row counts: the epsilon-constraint optimum is the best feasible
  // point found by any stage).
  struct Parsed {
    const StoredEvaluation* row;
    MetricMap m;
  };
  std::vector<Parsed> parsed;
  for (const auto& r : rows)
    if (r.ok()) parsed.push_back({&r, MetricsFromJson(nlohmann::json::parse(r.metrics))});
  const auto best_under = [&](const std::vector<MetricBound>& extra) -> const Parsed* {
    const Parsed* best = nullptr;
    double best_f = std::numeric_limits<double>::infinity();
    for (const auto& p : parsed) {
      const double f = goal.Minimised(p.m);
      if (std::isfinite(f) && f < best_f && goal.Feasible(p.m, extra)) {
        best_f = f;
        best = &p;
      }
    }
    return best;
  };
  const auto describe = [&](const Parsed* p) -> nlohmann::json {
    if (!p) return nullptr;
    return {{"eval_id", p->row->eval_id},
            {"parameters", nlohmann::json::parse(p->row->params)},
            {"objective", goal.Objective(p->m)},
            {"metrics", nlohmann::json::parse(p->row->metrics)}};
  };
  const Parsed* best = best_under({});
  nlohmann::json j = SummaryHeader(base.name, run_id, study_file, started);
  RecordRunInputs(j, spec.variables, opt);
  j["optimize"] = goal.ToJson();
  j["optimize"]["algorithm"] = ToString(spec.algorithm);
  j["optimize"]["evaluations"] = rows.size();
  j["optimize"]["message"] = message;
  j["optimize"]["complete"] = !sum.interrupted;
  j["optimum"] = describe(best);
  if (!sum.interrupted) {
    if (best) {
      sum.brief = fmt::format(
          "optimum: evaluation {}, {} = {:.6g} ({}), every constraint met; {} ({} evaluations "
          "stored)",
          best->row->eval_id, goal.ObjectiveName(), goal.Objective(best->m),
          goal.maximize ? "maximize" : "minimize", message, rows.size());
    } else {
      // The design closest to feasibility (least total scaled violation) and
      // what binds it: what an engineer relaxes or redesigns for.
      const Parsed* closest = nullptr;
      double least = std::numeric_limits<double>::infinity();
      for (const auto& p : parsed) {
        double v = 0.0;
        for (const auto& b : goal.constraints)
          for (bool lower : {true, false}) {
            if ((lower && !b.has_min) || (!lower && !b.has_max)) continue;
            const double c = b.Value(p.m, lower);
            v += std::isfinite(c) ? std::max(0.0, c) : 1e30;
          }
        if (v < least) {
          least = v;
          closest = &p;
        }
      }
      std::string binding;
      if (closest) {
        const auto violated = goal.Violations(closest->m);
        std::string list;
        for (const auto& x : violated) list += (list.empty() ? "" : "; ") + x;
        binding = fmt::format("; the closest, evaluation {}, violates {}", closest->row->eval_id,
                              list.empty() ? "nothing within the tolerance" : list);
        j["closest_infeasible"] = {{"eval_id", closest->row->eval_id},
                                   {"parameters", nlohmann::json::parse(closest->row->params)},
                                   {"violations", violated}};
      }
      sum.brief = fmt::format(
          "no feasible design among {} stored evaluations ({} failed){}; {} (summary.json "
          "'optimum' is null)",
          rows.size(),
          std::count_if(rows.begin(), rows.end(), [](const auto& r) { return !r.ok(); }), binding,
          message);
      sum.brief_is_warning = true;
    }
  }
  if (best) WriteBestOverrides(nlohmann::json::parse(best->row->params), checked, dir);
  if (spec.pareto.enabled) {
    // Per epsilon the best feasible design with metric <= epsilon; `dominated`
    // marks a point another epsilon's point beats in both metrics.
    std::vector<const Parsed*> front;
    for (double eps : epsilons) front.push_back(best_under(epsilon_bound(eps)));
    std::vector<ParetoPoint> points;
    nlohmann::json pj = nlohmann::json::array();
    for (size_t k = 0; k < front.size(); ++k) {
      const Parsed* p = front[k];
      ParetoPoint pt;
      pt.epsilon = epsilons[k];
      if (!p) {
        points.push_back(pt);
        pj.push_back({{"epsilon", epsilons[k]}, {"design", nullptr}});
        continue;
      }
      const double fo = goal.Objective(p->m), fm = p->m.at(spec.pareto.metric);
      for (const Parsed* q : front) {
        if (!q || q == p) continue;
        const double go = goal.Objective(q->m), gm = q->m.at(spec.pareto.metric);
        const bool better_o = goal.maximize ? go >= fo : go <= fo;
        if (better_o && gm <= fm && ((goal.maximize ? go > fo : go < fo) || gm < fm))
          pt.dominated = true;
      }
      pt.row = p->row;
      pt.objective = fo;
      pt.metric = fm;
      points.push_back(pt);
      pj.push_back(
          {{"epsilon", epsilons[k]}, {"design", describe(p)}, {"dominated", pt.dominated}});
    }
    j["pareto"] = {{"metric", spec.pareto.metric}, {"points", pj}};
    WriteParetoCsv(points, spec.pareto.metric, spec.variables, dir);
  }
  // Acceptance (nightly jobs): exit code 1 from the CLI when it fails.
  if (spec.acceptance.feasible || spec.acceptance.has_objective_bound) {
    std::vector<std::string> failures;
    if (spec.acceptance.feasible && !best) failures.push_back("no feasible design was found");
    if (spec.acceptance.has_objective_bound) {
      const double bound = spec.acceptance.objective_bound;
      if (!best)
        failures.push_back(
            fmt::format("no feasible design to compare with the objective bound {}", Num(bound)));
      else if (goal.maximize ? !(goal.Objective(best->m) >= bound)
                             : !(goal.Objective(best->m) <= bound))
        failures.push_back(fmt::format("the best feasible objective {} is not {} {}",
                                       Num(goal.Objective(best->m)),
                                       goal.maximize ? ">=" : "<=", Num(bound)));
    }
    sum.acceptance_failed = !failures.empty();
    sum.acceptance_message = fmt::format("{}", fmt::join(failures, "; "));
    j["acceptance"] = {{"passed", failures.empty()}, {"failures", failures}};
  }
  WriteSweepSummary(j, dir);
  return sum;
}

SweepSummary RunFit(const ConfigNode& root, const std::string& study_file, const std::string& dir,
                    const SweepOptions& opt) {
  const StopScope stop_scope;
  const std::string started = UtcNowIso();
  const Study base = ParseStudy(root, study_file);
  if (!base.fit.enabled) throw std::logic_error("RunFit: the study has no fit block");
  const FitSpec& spec = base.fit;
  const std::vector<SweepVariable> checked =
      CheckVariables(root, study_file, spec.variables, 2, "fit");
  RunDirectory run_dir(dir, opt.resume, root, base.name, study_file);
  ResultStore& store = run_dir.store();
  const std::string run_id = run_dir.run_id();
  SweepSummary sum;
  // Each iteration evaluates the model at the point and 2 per variable
  // (central differences): the progress total is an estimate.
  Progress progress(fmt::format("fit '{}'", base.name),
                    spec.max_iterations * (1 + 2 * static_cast<int>(spec.variables.size())), stderr,
                    isatty(fileno(stderr)) != 0);
  SequentialEvaluator evaluate(root, study_file, spec.variables, &store, run_id, opt.cache,
                               &progress, &sum);
  FitProblem fp;
  for (const auto& v : spec.variables) {
    fp.lower.push_back(v.values[0]);
    fp.upper.push_back(v.values[1]);
    fp.p0.push_back(v.values[2]);
  }
  for (const auto& d : spec.data) {
    fp.measured.push_back(d.value);
    fp.scale.push_back(d.scale);
  }
  fp.huber = spec.huber;
  fp.model = [&](const std::vector<double>& p) {
    bool ok = false;
    const auto& m = evaluate(p, &ok);
    if (!ok) throw std::runtime_error("the evaluation failed");
    std::vector<double> out;
    for (const auto& d : spec.data) {
      auto it = m.find(d.metric);
      if (it == m.end() || !std::isfinite(it->second))
        throw std::runtime_error(fmt::format("metric '{}' missing", d.metric));
      out.push_back(it->second);
    }
    return out;
  };
  openblas_set_num_threads(1);
  spdlog::info("fit '{}': {} variable(s) to {} value(s) of {}", base.name, spec.variables.size(),
               spec.data.size(), spec.data_file);
  fp.stop_requested = StopRequested;
  const FitResult fr = Fit(fp, spec.max_iterations);
  sum.interrupted = fr.stopped || evaluate.stopped();
  progress.Finish();
  const auto rows = WriteTables(store, run_id, spec.variables, dir);
  sum.total = static_cast<int>(rows.size());
  nlohmann::json j = SummaryHeader(base.name, run_id, study_file, started);
  RecordRunInputs(j, spec.variables, opt);
  nlohmann::json fj = {
      {"data_file", spec.data_file}, {"evaluations", rows.size()}, {"complete", !sum.interrupted}};
  if (!sum.interrupted) {
    nlohmann::json params = nlohmann::json::object();
    for (size_t v = 0; v < spec.variables.size(); ++v) {
      double x = fr.p[v];
      if (spec.variables[v].integer) x = std::round(x);
      params[spec.variables[v].name] = x;
    }
    // The model at the fitted point (an evaluation the fit made; no new one).
    bool ok = false;
    const auto m = evaluate(fr.p, &ok);
    nlohmann::json res = nlohmann::json::array();
    for (size_t k = 0; k < spec.data.size(); ++k) {
      const auto& d = spec.data[k];
      auto it = m.find(d.metric);
      const double model = ok && it != m.end() ? it->second : std::nan("");
      res.push_back({{"metric", d.metric},
                     {"measured", d.value},
                     {"model", std::isfinite(model) ? nlohmann::json(model) : nlohmann::json()},
                     {"residual", k < fr.residuals.size() ? fr.residuals[k] : std::nan("")}});
    }
    fj["parameters"] = params;
    fj["residuals"] = res;
    fj["cost"] = fr.cost;
    fj["iterations"] = fr.iterations;
    fj["converged"] = fr.converged;
    fj["message"] = fr.message;
    sum.brief = fmt::format("fit: cost {:.6g} after {} iterations, {}; {}", fr.cost, fr.iterations,
                            fr.converged ? "converged" : "not converged", fr.message);
    sum.brief_is_warning = !fr.converged;
    fj["huber"] = spec.huber;
    WriteBestOverrides(params, checked, dir);
  }
  j["fit"] = fj;
  WriteSweepSummary(j, dir);
  return sum;
}

}  // namespace ambsynth
