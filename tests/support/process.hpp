#pragma once
// A child process for tests that need two real processes at once (the DDS link): started through
// the shell with stderr to a file, waited for with a timeout, killed on purpose.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

namespace wbc::test {

class Process {
 public:
  // Runs `cmd` (a program and its arguments, shell-quoted) in `cwd`, stdout and stderr appended to
  // `log`. The child is the program itself (exec), so kill() reaches it.
  Process(const std::string& cmd, const std::filesystem::path& log, const std::filesystem::path& cwd = ".")
      : log_(log) {
    pid_ = ::fork();
    if (pid_ == 0) {
      if (::chdir(cwd.c_str()) != 0) ::_exit(126);
      const std::string full = "exec " + cmd + " >>" + log.string() + " 2>&1";
      ::execl("/bin/sh", "sh", "-c", full.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~Process() {
    if (running()) kill(SIGKILL);
    wait(std::chrono::seconds(5));
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  bool running() { return pid_ > 0 && !done_ && !poll(); }
  pid_t pid() const { return pid_; }
  void kill(int sig) {
    if (pid_ > 0 && !done_) ::kill(pid_, sig);
  }
  // The exit code, -signal when killed, or -1000 if still running after `timeout`.
  int wait(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!done_ && !poll()) {
      if (std::chrono::steady_clock::now() > end) return -1000;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return code_;
  }
  const std::filesystem::path& log() const { return log_; }

 private:
  bool poll() {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) != pid_) return false;
    done_ = true;
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? -WTERMSIG(status) : -1;
    return true;
  }
  pid_t pid_ = -1;
  bool done_ = false;
  int code_ = -1;
  std::filesystem::path log_;
};

}  // namespace wbc::test
