#include "ambsynth/engine/executor.h"

#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace ambsynth {

void ThreadExecutor::Run(const std::vector<int>& ids, const Evaluate& evaluate,
                         const Commit& commit, const std::function<bool()>& stop) {
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mu;
  std::exception_ptr error;  // the first commit failure; rethrown after the join
  // The first failure (of a commit or an evaluation) is recorded under the
  // same lock that serialises the commits, so no commit follows it.
  const auto record = [&](std::exception_ptr e) {
    if (!error) error = e;
    failed.store(true);
  };
  auto worker = [&](int wid) {
    while (!failed.load() && !stop()) {
      const size_t k = next.fetch_add(1);
      if (k >= ids.size()) return;
      StoredEvaluation row;
      try {
        row = evaluate(ids[k], wid);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        record(std::current_exception());
        return;
      }
      std::lock_guard<std::mutex> lock(mu);
      if (failed.load()) return;  // another worker failed: commit nothing more
      try {
        commit(row);
      } catch (...) {
        record(std::current_exception());
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int w = 1; w < jobs_; ++w) threads.emplace_back(worker, w);
  worker(0);
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace ambsynth
