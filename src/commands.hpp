#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace sinter::app {

struct RunOptions {
  std::filesystem::path scene;
  std::filesystem::path out;
  std::vector<std::string> overrides;
  bool resume = false;
  bool quiet = false;
};

struct SweepOptions {
  std::filesystem::path scene;
  std::filesystem::path out;
  std::vector<std::string> overrides;
  std::vector<std::string> vary;  // key=start:stop:count or key=v1,v2,...
  unsigned jobs = 0;              // 0 = hardware threads
  bool quiet = false;
};

// Each returns the process exit status: 0 success, 2 bad input, 1 failure.
int run_command(const RunOptions& o);
int check_command(const std::filesystem::path& scene, const std::vector<std::string>& overrides);
int sweep_command(const SweepOptions& o);
int dem_command(const RunOptions& o);

}  // namespace sinter::app
