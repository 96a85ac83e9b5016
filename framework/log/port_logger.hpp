#pragma once
// --log: one CSV file per recorded port (DIR/instance.port.csv), a row per tick. The real-time
// loop only copies each port's columns into a preallocated ring; a writer thread formats and
// writes them, so the loop does no I/O and no allocation. When the disk falls behind the loop
// waits rather than drop rows (logs are complete, runs stay deterministic).
// Files are written as DIR/instance.port.csv.partial and renamed to .csv when finish() has flushed
// them to the disk: a .csv is complete. A failed write stops the logging: record() then throws
// RunError naming the file (the run ends, exit 1) and the files stay .partial.

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "graph/graph.hpp"

namespace wbc {

class PortLogger {
 public:
  // Opens the files (creates dir) and writes the headers. Throws RunError on I/O failure.
  // file_names(): what it writes in dir, for the log directory's manifest.
  PortLogger(const std::string& dir, const std::vector<LoggedPort>& ports,
             size_t ring_rows = 4096);
  ~PortLogger();  // flushes and closes
  PortLogger(const PortLogger&) = delete;
  PortLogger& operator=(const PortLogger&) = delete;

  void record(double time);  // real-time safe; throws RunError once a write has failed
  void finish();             // drain, flush, close, rename; idempotent; throws RunError on a failure
  size_t file_count() const { return files_.size(); }
  static std::vector<std::string> file_names(const std::vector<LoggedPort>& ports);

 private:
  struct File {
    const LoggedPort* port;
    std::FILE* f;
    size_t offset, width;  // columns within a ring row
    std::string tmp, path;
  };
  void writer();
  std::vector<LoggedPort> ports_;
  std::vector<File> files_;
  size_t row_width_ = 1;
  size_t rows_;
  std::vector<double> ring_;
  std::atomic<std::uint64_t> head_{0}, tail_{0};  // rows written by the loop / by the writer
  std::atomic<bool> done_{false};
  std::atomic<bool> failed_{false};
  std::string error_;  // the first failure (written by the writer before failed_)
  bool finished_ = false;
  std::mutex m_;
  std::condition_variable cv_;
  std::thread thread_;
};

}  // namespace wbc
