#include "wbc/data_path.hpp"

#include <unistd.h>

#include <filesystem>
#include <vector>

namespace fs = std::filesystem;

namespace wbc {

namespace {
std::vector<fs::path> candidates(const std::string& path) {
  std::vector<fs::path> c{fs::path(path)};
  if (fs::path(path).is_absolute()) return c;
  char buf[4096];
  ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) {
    buf[n] = 0;
    c.push_back(fs::path(buf).parent_path().parent_path() / "share" / "wbc" / path);
  }
  c.push_back(fs::path(WBC_SOURCE_DIR) / path);
  return c;
}
}  // namespace

std::string find_data_file(const std::string& path) {
  std::error_code ec;
  for (const auto& p : candidates(path))
    if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
  return {};
}

std::string data_search_text(const std::string& path) {
  std::string s;
  for (const auto& p : candidates(path)) s += (s.empty() ? "" : ", ") + p.lexically_normal().string();
  return s;
}

}  // namespace wbc
