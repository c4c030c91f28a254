#pragma once
// Work on an image in 16 x 16 tiles, shared out to a pool of threads
// through one atomic counter, so that fast and slow parts of the image
// even out. Each thread works on a state of its own (its query context,
// mailbox and counters), padded to whole cache lines so that no two threads
// ever write to the same line.

#include "render/thread_pool.h"

#include <algorithm>
#include <atomic>
#include <functional>
#include <optional>
#include <vector>

namespace kdtrace {

constexpr int kTileSize = 16;

// A tile of pixels: [x0, x1) x [y0, y1).
struct Tile {
  int x0, y0, x1, y1;
};

inline std::vector<Tile> imageTiles(int width, int height) {
  std::vector<Tile> tiles;
  for (int y = 0; y < height; y += kTileSize)
    for (int x = 0; x < width; x += kTileSize)
      tiles.push_back({x, y, std::min(x + kTileSize, width), std::min(y + kTileSize, height)});
  return tiles;
}

// Calls work(tile, state) for every tile, on `threads` threads (the caller
// and the shared pool's), each with the state make_state() gave it; returns
// the states, one per thread. progress, if given, is called by the first
// thread with the fraction of tiles taken.
template <typename MakeState, typename Work>
auto forEachTile(int width, int height, int threads, MakeState make_state, Work work,
                 const std::function<void(double)>& progress = {}) {
  using State = decltype(make_state());
  struct alignas(64) Padded {
    std::optional<State> state;
  };
  const std::vector<Tile> tiles = imageTiles(width, height);
  std::vector<Padded> states(static_cast<std::size_t>(threads));
  std::atomic<std::size_t> next{0};
  auto run = [&](int thread) {
    // Each thread makes its own state: the making (a mailbox of a stamp per
    // triangle, say) is shared out too, and its memory is first touched by
    // the thread that uses it.
    State& state = states[static_cast<std::size_t>(thread)].state.emplace(make_state());
    for (std::size_t t; (t = next.fetch_add(1, std::memory_order_relaxed)) < tiles.size();) {
      work(tiles[t], state);
      if (thread == 0 && progress) progress(double(std::min(next.load(), tiles.size())) / tiles.size());
    }
  };
  ThreadPool::shared().run(threads, run);
  std::vector<State> result;
  for (Padded& p : states) result.push_back(std::move(*p.state));
  return result;
}

}  // namespace kdtrace
