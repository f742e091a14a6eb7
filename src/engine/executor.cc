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
  auto worker = [&](int wid) {
    while (!failed.load() && !stop()) {
      const size_t k = next.fetch_add(1);
      if (k >= ids.size()) return;
      try {
        const StoredEvaluation row = evaluate(ids[k], wid);
        std::lock_guard<std::mutex> lock(mu);
        if (failed.load()) return;  // another worker's commit failed: store nothing more
        commit(row);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        failed.store(true);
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
