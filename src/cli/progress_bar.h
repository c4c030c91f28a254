#pragma once
// A progress bar on standard error for renders that take longer than a
// second, shown only when standard error is a terminal.

#include <chrono>
#include <functional>
#include <string>

namespace kdtrace {

class ProgressBar {
public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();  // ends the bar's line if it was shown

  // The callback for RenderSettings::progress; empty when not a terminal.
  std::function<void(double)> callback();

private:
  void update(double fraction);

  std::string label_;
  bool terminal_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace kdtrace
