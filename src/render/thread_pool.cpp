#include "render/thread_pool.h"

#include <exception>

namespace kdtrace {

ThreadPool& ThreadPool::shared() {
  static ThreadPool pool;
  return pool;
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void ThreadPool::run(int count, const std::function<void(int)>& task) {
  std::lock_guard<std::mutex> one_run(run_mutex_);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    while (static_cast<int>(workers_.size()) < count - 1)
      workers_.emplace_back(&ThreadPool::serve, this, static_cast<int>(workers_.size()) + 1);
    task_ = &task;
    count_ = count;
    pending_ = count - 1;
    ++run_number_;
  }
  wake_.notify_all();
  // The workers hold task: they finish before run returns, even when the
  // caller's call throws.
  std::exception_ptr failure;
  try {
    task(0);
  } catch (...) {
    failure = std::current_exception();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  finished_.wait(lock, [&] { return pending_ == 0; });
  if (failure) std::rethrow_exception(failure);
}

void ThreadPool::serve(int index) {
  std::uint64_t served = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [&] { return stopping_ || run_number_ != served; });
    if (stopping_) return;
    served = run_number_;
    if (index >= count_) continue;  // not needed this run
    const std::function<void(int)>& task = *task_;
    lock.unlock();
    task(index);
    lock.lock();
    if (--pending_ == 0) finished_.notify_one();
  }
}

}  // namespace kdtrace
