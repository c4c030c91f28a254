#pragma once
// Threads kept from one image to the next. Starting a thread and joining it
// costs some 70 microseconds on the benchmark's machine, 3 % of a
// two-thread image of the course's teapot; waking a waiting one costs a
// tenth of that.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace kdtrace {

class ThreadPool {
public:
  ThreadPool() = default;
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ~ThreadPool();

  // The pool the renderer and the benchmark share.
  static ThreadPool& shared();

  // Calls task(i) for each i in [0, count), task(0) on the calling thread
  // and the others on the pool's threads (started as they are first
  // needed), and returns once every call has, rethrowing what task(0)
  // threw (a worker's exception ends the program, as a thread's does). One
  // run at a time: a second caller waits for the first.
  void run(int count, const std::function<void(int)>& task);

private:
  void serve(int index);

  std::mutex run_mutex_;  // one run at a time
  std::mutex mutex_;      // guards what follows
  std::condition_variable wake_, finished_;
  std::vector<std::thread> workers_;  // worker k runs task(k + 1)
  const std::function<void(int)>* task_ = nullptr;
  std::uint64_t run_number_ = 0;
  int count_ = 0;    // the calls of the present run
  int pending_ = 0;  // its calls on workers not yet returned
  bool stopping_ = false;
};

}  // namespace kdtrace
