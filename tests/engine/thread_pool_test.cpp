// The thread pool the renderer and the benchmark share: every call made
// once, on as many threads as asked, and the pool reused from run to run.

#include "render/thread_pool.h"
#include "render/tile_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace kdtrace {
namespace {

TEST(ThreadPool, CallsEachIndexOnceOnItsOwnThread) {
  ThreadPool pool;
  for (int count : {1, 3, 2, 4, 1}) {
    std::vector<int> calls(static_cast<std::size_t>(count), 0);
    std::vector<std::thread::id> threads(static_cast<std::size_t>(count));
    pool.run(count, [&](int i) {
      ++calls[static_cast<std::size_t>(i)];
      threads[static_cast<std::size_t>(i)] = std::this_thread::get_id();
    });
    // run returns after every call: each was made exactly once.
    for (int c : calls) EXPECT_EQ(c, 1) << count << " calls";
    EXPECT_EQ(threads[0], std::this_thread::get_id()) << "call 0 is the caller's";
    EXPECT_EQ(std::set<std::thread::id>(threads.begin(), threads.end()).size(), static_cast<std::size_t>(count));
  }
}

TEST(ThreadPool, RunsFromTwoCallersOneAfterTheOther) {
  ThreadPool pool;
  std::atomic<int> inside{0}, most_inside{0}, calls{0};
  const auto task = [&](int) {
    const int now = ++inside;
    int seen = most_inside.load();
    while (now > seen && !most_inside.compare_exchange_weak(seen, now)) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ++calls;
    --inside;
  };
  std::thread other([&] {
    for (int k = 0; k < 20; ++k) pool.run(2, task);
  });
  for (int k = 0; k < 20; ++k) pool.run(2, task);
  other.join();
  EXPECT_EQ(calls.load(), 80);
  EXPECT_LE(most_inside.load(), 2) << "two runs overlapped";
}

TEST(ThreadPool, RethrowsTheCallersExceptionOnceTheWorkersAreDone) {
  ThreadPool pool;
  std::atomic<int> worker_calls{0};
  EXPECT_THROW(pool.run(3,
                        [&](int i) {
                          if (i == 0) throw std::runtime_error("caller's call fails");
                          std::this_thread::sleep_for(std::chrono::milliseconds(5));
                          ++worker_calls;
                        }),
               std::runtime_error);
  EXPECT_EQ(worker_calls.load(), 2);
  pool.run(2, [&](int) { ++worker_calls; });  // the pool still serves
  EXPECT_EQ(worker_calls.load(), 4);
}

TEST(ForEachTile, GivesEveryTileToOneThreadOnce) {
  struct State {
    std::vector<Tile> tiles;
  };
  for (int threads : {1, 2, 3}) {
    const auto states = forEachTile(
        100, 70, threads, [] { return State(); }, [](const Tile& tile, State& state) { state.tiles.push_back(tile); });
    ASSERT_EQ(states.size(), static_cast<std::size_t>(threads));
    std::size_t pixels = 0, tiles = 0;
    for (const State& s : states) {
      tiles += s.tiles.size();
      for (const Tile& t : s.tiles) pixels += static_cast<std::size_t>((t.x1 - t.x0) * (t.y1 - t.y0));
    }
    EXPECT_EQ(tiles, imageTiles(100, 70).size());
    EXPECT_EQ(pixels, 100u * 70u);
  }
}

}  // namespace
}  // namespace kdtrace
