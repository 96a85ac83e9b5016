#include "output/log_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "output/output_file.hpp"
#include "wbc/error.hpp"

namespace wbc {

namespace {
constexpr const char* kLock = ".wbc_host.lock";
constexpr const char* kManifest = "wbc_log_files.txt";
}  // namespace

LogDir::LogDir(const std::string& dir) : dir_(dir) {
  const SourceLoc loc{"", 0, "--log " + dir};
  std::error_code ec;
  created_ = !std::filesystem::exists(dir, ec);
  std::filesystem::create_directories(dir, ec);
  if (ec) throw ConfigError(loc, "cannot create directory: " + ec.message());
  const std::string lock = dir + "/" + kLock;
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw ConfigError(loc, "cannot open " + lock + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {0};
    const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    throw ConfigError(loc, std::string("in use by another run") +
                               (n > 0 ? " (pid " + std::string(pid, static_cast<size_t>(n)) + ")" : ""));
  }
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size()))
    throw ConfigError(loc, "cannot write " + lock + ": " + std::strerror(errno));
}

LogDir::~LogDir() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

void LogDir::abandon() {
  if (!created_ || fd_ < 0) return;
  std::error_code ec;
  std::filesystem::remove(dir_ + "/" + kLock, ec);
  ::close(fd_);
  fd_ = -1;
  std::filesystem::remove(dir_, ec);  // only if empty
}

void LogDir::replace_earlier_run(const std::vector<std::string>& names) {
  const std::string manifest = dir_ + "/" + kManifest;
  std::ifstream in(manifest);
  for (std::string name; std::getline(in, name);) {
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..") continue;
    std::error_code ec;
    std::filesystem::remove(dir_ + "/" + name, ec);
    if (ec) throw RunError("--log " + dir_ + ": cannot remove the earlier run's " + name + ": " + ec.message());
  }
  std::string text;
  for (const auto& n : names) text += n + "\n";
  write_file_atomically(manifest, text, "--log");
}

}  // namespace wbc
