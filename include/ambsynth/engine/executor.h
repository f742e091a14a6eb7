// Where a sweep's evaluations run: the seam between the engine (which owns
// the study, the store and the order of evaluations) and the machinery that
// runs them. The engine hands an executor the evaluation ids still to do, a
// function that evaluates one (it returns the finished row: parameters,
// metrics or the failure, timings; it touches no shared state but the
// thread-safe evaluator cache), and a function that commits a row to the
// store. The executor calls `evaluate` wherever it runs work (this process's
// threads: ThreadExecutor; a distributed executor: its workers) and `commit`
// for every finished row, one at a time, in this process. It hands out no new
// evaluation once `stop()` is true; rows in flight are still committed.
#pragma once

#include <functional>
#include <vector>

#include "ambsynth/study/result_store.h"

namespace ambsynth {

class Executor {
 public:
  using Evaluate = std::function<StoredEvaluation(int eval_id, int worker)>;
  using Commit = std::function<void(const StoredEvaluation& row)>;

  virtual ~Executor() = default;
  /// Runs `evaluate` for the ids (any order, any worker) and `commit` for each
  /// result. An exception from `commit` stops the run (no new work) and is
  /// rethrown when the work in flight has ended.
  virtual void Run(const std::vector<int>& ids, const Evaluate& evaluate, const Commit& commit,
                   const std::function<bool()>& stop) = 0;
  /// How many evaluations may run at once.
  virtual int workers() const = 0;
};

/// Evaluations on `jobs` threads of this process (the calling thread is one
/// of them), each taking the next id as it finishes one; commits are
/// serialised by a lock.
class ThreadExecutor final : public Executor {
 public:
  explicit ThreadExecutor(int jobs) : jobs_(jobs < 1 ? 1 : jobs) {}
  void Run(const std::vector<int>& ids, const Evaluate& evaluate, const Commit& commit,
           const std::function<bool()>& stop) override;
  int workers() const override { return jobs_; }

 private:
  int jobs_;
};

}  // namespace ambsynth
