#pragma once
// One updating progress line on a terminal (layer k/N, stage, elapsed, ETA),
// plain lines when stderr is a file or pipe, nothing with --quiet.
#include <chrono>
#include <string>

namespace sinter::app {

class Progress {
public:
  Progress(int total_layers, int first_layer, bool quiet);
  void stage(int layer, const char* stage);
  void layer_done(int layer);
  void finish();

private:
  void print(int layer, const char* stage, int completed);
  int total_, first_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_;
  std::size_t last_width_ = 0;
};

}  // namespace sinter::app
