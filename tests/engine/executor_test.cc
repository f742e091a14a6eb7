// The executor seam (engine/executor.h): the thread executor runs each
// evaluation once and stops on request or on a failed commit; a sweep run
// through another executor (here: serial, in reverse order) stores the same
// rows as through threads.
#include "ambsynth/engine/executor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambsynth/engine/sweep.h"
#include "ambsynth/study/config_tree.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

TEST(ThreadExecutor, RunsEveryIdOnceAndCommitsSerially) {
  std::vector<int> ids(100);
  for (int i = 0; i < 100; ++i) ids[i] = 3 * i;
  std::multiset<int> committed;
  std::atomic<int> inside{0};
  int most_inside = 0;
  ThreadExecutor ex(3);
  EXPECT_EQ(ex.workers(), 3);
  ex.Run(
      ids,
      [](int id, int worker) {
        StoredEvaluation r;
        r.eval_id = id;
        r.worker = worker;
        return r;
      },
      [&](const StoredEvaluation& r) {
        most_inside = std::max(most_inside, ++inside);  // commits never overlap
        committed.insert(r.eval_id);
        --inside;
      },
      [] { return false; });
  EXPECT_EQ(committed, std::multiset<int>(ids.begin(), ids.end()));
  EXPECT_EQ(most_inside, 1);
}

TEST(ThreadExecutor, StopsOnRequestAndOnAFailedCommit) {
  std::vector<int> ids(1000);
  for (int i = 0; i < 1000; ++i) ids[i] = i;
  std::atomic<int> done{0};
  ThreadExecutor ex(2);
  const auto eval = [](int id, int) {
    StoredEvaluation r;
    r.eval_id = id;
    return r;
  };
  ex.Run(
      ids, eval, [&](const StoredEvaluation&) { ++done; }, [&] { return done.load() >= 10; });
  EXPECT_GE(done.load(), 10);
  EXPECT_LE(done.load(), 12);  // at most the evaluations in flight finish
  int commits = 0;
  EXPECT_THROW(ex.Run(
                   ids, eval,
                   [&](const StoredEvaluation&) {
                     if (++commits == 5) throw std::runtime_error("disk full");
                   },
                   [] { return false; }),
               std::runtime_error);
  EXPECT_EQ(commits, 5);  // nothing is committed after the failure
}

// Serial, last id first: another place to run the same evaluations.
class ReverseExecutor final : public Executor {
 public:
  void Run(const std::vector<int>& ids, const Evaluate& evaluate, const Commit& commit,
           const std::function<bool()>& stop) override {
    for (auto it = ids.rbegin(); it != ids.rend() && !stop(); ++it) commit(evaluate(*it, 7));
    ++runs;
  }
  int workers() const override { return 1; }
  int runs = 0;
};

TEST(Executor, ASweepThroughAnotherExecutorStoresTheSameRows) {
  TempDir dir;
  const std::string file = SourcePath("tests/engine/data/sweep_small.yaml");
  ConfigNode root = LoadConfigFile(file);
  ApplyOverride(&root, "sweep.variables.ka.points=4");
  ApplyOverride(&root, "sweep.variables.kb.points=3");
  SweepOptions threads;
  threads.jobs = 2;
  const SweepSummary a = RunSweep(root, file, dir.File("threads"), threads);
  ReverseExecutor reverse;
  SweepOptions other;
  other.executor = &reverse;
  const SweepSummary b = RunSweep(root, file, dir.File("reverse"), other);
  EXPECT_EQ(reverse.runs, 1);
  EXPECT_EQ(a.ok, 12);
  EXPECT_EQ(b.ok, 12);
  const auto rows = [](const std::string& d) {
    return ResultStore(d + "/store.sqlite", ResultStore::Access::kReadOnly).Rows("");
  };
  const auto ra = rows(dir.File("threads")), rb = rows(dir.File("reverse"));
  ASSERT_EQ(ra.size(), 12u);
  ASSERT_EQ(rb.size(), 12u);
  for (size_t i = 0; i < ra.size(); ++i) {
    EXPECT_EQ(ra[i].eval_id, rb[i].eval_id);
    EXPECT_EQ(ra[i].params, rb[i].params);
    EXPECT_EQ(ra[i].metrics, rb[i].metrics);  // bit for bit: the same JSON text
    EXPECT_EQ(rb[i].worker, 7);
  }
  const auto header = [](const std::string& path) {
    const std::string t = testing::ReadText(path);
    return t.substr(0, t.find('\n'));
  };
  EXPECT_EQ(header(dir.File("threads/evaluations.csv")),
            header(dir.File("reverse/evaluations.csv")));
}

}  // namespace
}  // namespace ambsynth
