#include "output/output_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "wbc/error.hpp"

namespace wbc {

namespace fs = std::filesystem;

namespace {

std::string cause() { return std::strerror(errno); }

bool under(const fs::path& p, const char* root) {
  const fs::path r(root);
  auto it = p.begin();
  for (const auto& part : r) {
    if (it == p.end() || *it != part) return false;
    ++it;
  }
  return true;
}

}  // namespace

void check_output_target(const std::string& option, const std::string& path, bool directory,
                         const std::vector<std::string>& inputs) {
  const SourceLoc loc{"", 0, option};
  std::error_code ec;
  const fs::path abs = fs::weakly_canonical(fs::absolute(path, ec), ec);
  for (const char* root : {"/proc", "/sys", "/dev"})
    if (under(abs, root)) throw ConfigError(loc, std::string("not a place for output (") + root + ")");
  const fs::file_status st = fs::status(abs, ec);
  if (fs::exists(st)) {
    if (directory && !fs::is_directory(st)) throw ConfigError(loc, "exists and is not a directory");
    if (!directory && fs::is_directory(st)) throw ConfigError(loc, "is a directory");
    if (!directory && !fs::is_regular_file(st)) throw ConfigError(loc, "exists and is not a regular file");
  }
  for (const auto& in : inputs) {
    std::error_code e2;
    if (fs::exists(abs, e2) && fs::equivalent(abs, in, e2))
      throw ConfigError(loc, "is an input of this run (" + in + ")");
  }
  // The directory that has to exist and take new files: the target's parent (a file, or a
  // directory to create), or the directory itself.
  fs::path dir = directory && fs::is_directory(st) ? abs : abs.parent_path();
  if (directory)  // create_directories makes the missing levels: the nearest existing one must be writable
    while (!dir.empty() && !fs::exists(dir, ec) && dir != dir.root_path()) dir = dir.parent_path();
  if (!fs::is_directory(dir, ec)) throw ConfigError(loc, "no directory " + dir.string() + " to write into");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw ConfigError(loc, "cannot write into " + dir.string() + ": " + cause());
}

void commit_file(std::FILE* f, const std::string& tmp, const std::string& path, const std::string& what) {
  bool ok = std::fflush(f) == 0 && !std::ferror(f);
  std::string why = ok ? "" : cause();
  if (ok && ::fsync(::fileno(f)) != 0) {
    ok = false;
    why = cause();
  }
  if (std::fclose(f) != 0 && ok) {
    ok = false;
    why = cause();
  }
  if (ok && std::rename(tmp.c_str(), path.c_str()) != 0) {
    ok = false;
    why = cause();
  }
  if (!ok) {
    std::remove(tmp.c_str());
    throw RunError(what + " " + path + ": " + why);
  }
}

void write_file_atomically(const std::string& path, const std::string& text, const std::string& what) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) throw RunError(what + " " + path + ": " + cause());
  if (std::fwrite(text.data(), 1, text.size(), f) != text.size()) {
    const std::string why = cause();
    std::fclose(f);
    std::remove(tmp.c_str());
    throw RunError(what + " " + path + ": " + why);
  }
  commit_file(f, tmp, path, what);
}

}  // namespace wbc
