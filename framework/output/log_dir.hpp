#pragma once
// A --log directory, owned by one run at a time: an exclusive lock on DIR/.wbc_host.lock (flock:
// released when the process ends, however it ends), and DIR/wbc_log_files.txt, the files the run
// writes there. The next run removes those before it writes its own, so the directory never holds
// an earlier run's logs beside the new ones; files the host did not write are left alone.

#include <string>
#include <vector>

namespace wbc {

class LogDir {
 public:
  // Creates the directory and takes the lock. ConfigError naming --log when another run holds it.
  explicit LogDir(const std::string& dir);
  ~LogDir();
  LogDir(const LogDir&) = delete;
  LogDir& operator=(const LogDir&) = delete;

  // Removes the files the manifest names (plain file names in the directory), then writes the new
  // manifest: `names`. Throws RunError on I/O failure.
  void replace_earlier_run(const std::vector<std::string>& names);
  // The run did not start (its graph failed to configure): a directory this run created is
  // removed again; an existing one is left as it was (its earlier run untouched).
  void abandon();
  const std::string& path() const { return dir_; }

 private:
  std::string dir_;
  int fd_ = -1;
  bool created_ = false;  // the directory did not exist before
};

}  // namespace wbc
