#include "progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace sinter::app {

Progress::Progress(int total_layers, int first_layer, bool quiet)
    : total_(total_layers), first_(first_layer), quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

void Progress::print(int layer, const char* stage, int completed) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string eta = "--";  // from the layers completed in this process
  if (completed > 0) eta = fmt::format("{:.0f} s", elapsed / completed * (total_ - first_ + 1 - completed));
  const std::string line = fmt::format("layer {}/{}  {:<11}  elapsed {:.1f} s  ETA {}", layer, total_, stage, elapsed, eta);
  if (tty_) {
    const std::size_t pad = last_width_ > line.size() ? last_width_ - line.size() : 0;
    fmt::print(stderr, "\r{}{}", line, std::string(pad, ' '));
    std::fflush(stderr);
    last_width_ = line.size();
  } else {
    fmt::print(stderr, "{}\n", line);
  }
}

void Progress::stage(int layer, const char* stage) {
  if (!quiet_ && tty_) print(layer, stage, layer - first_);
}

// Off a terminal, one plain line per completed layer keeps logs short.
void Progress::layer_done(int layer) {
  if (!quiet_ && !tty_) print(layer, "done", layer - first_ + 1);
}

void Progress::finish() {
  if (!quiet_ && tty_) fmt::print(stderr, "\n");
}

}  // namespace sinter::app
