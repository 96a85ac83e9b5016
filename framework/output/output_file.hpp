#pragma once
// What the host writes (--summary, --log): targets checked before anything runs, and whole files
// written so that a reader finds them complete or not at all.

#include <cstdio>
#include <string>
#include <vector>

namespace wbc {

// Refuses (ConfigError naming `option`, e.g. "--summary out.json") an output that cannot be or
// must not be written: a file under /proc, /sys or /dev, an existing directory, FIFO or device, a
// missing or unwritable directory to put it in, or one of the run's `inputs` (graph files, the
// files its parameters name). `directory`: the target is a directory (--log), created if missing.
void check_output_target(const std::string& option, const std::string& path, bool directory,
                         const std::vector<std::string>& inputs);

// Writes `text` to PATH.tmp-PID, flushes it to the disk (fsync) and renames it over `path`, so that
// `path` is the old file or the whole new one. Every step checked: RunError "`what` PATH: cause",
// the temporary file removed.
void write_file_atomically(const std::string& path, const std::string& text, const std::string& what);

// The same steps for a file written piecewise (the logs): flush, fsync and close `f`, checked, then
// rename `tmp` to `path`. Throws RunError naming `what` and `path`.
void commit_file(std::FILE* f, const std::string& tmp, const std::string& path, const std::string& what);

}  // namespace wbc
