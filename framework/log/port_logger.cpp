#include "log/port_logger.hpp"

#include <charconv>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "output/output_file.hpp"

namespace wbc {

PortLogger::PortLogger(const std::string& dir, const std::vector<LoggedPort>& ports,
                       size_t ring_rows)
    : ports_(ports), rows_(ring_rows) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RunError("--log " + dir + ": cannot create directory: " + ec.message());
  for (const auto& p : ports_) {
    std::vector<std::string> cols;
    p.type->columns(p.value, cols);
    const std::string path = dir + "/" + p.name + ".csv", tmp = path + ".partial";
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) throw RunError("--log: cannot write " + tmp + ": " + std::strerror(errno));
    files_.push_back({nullptr, f, row_width_, cols.size(), tmp, path});
    std::string header = "time";
    for (const auto& c : cols) header += "," + c;
    header += "\n";
    if (std::fputs(header.c_str(), f) == EOF) throw RunError("--log: cannot write " + tmp + ": " + std::strerror(errno));
    row_width_ += cols.size();
  }
  for (size_t i = 0; i < files_.size(); ++i) files_[i].port = &ports_[i];
  ring_.assign(rows_ * row_width_, 0.0);
  thread_ = std::thread([this] { writer(); });
}

PortLogger::~PortLogger() {
  try {
    finish();
  } catch (const RunError&) {  // reported by an explicit finish(); a destructor cannot throw
  }
}

std::vector<std::string> PortLogger::file_names(const std::vector<LoggedPort>& ports) {
  std::vector<std::string> names;
  for (const auto& p : ports) {
    names.push_back(p.name + ".csv");
    names.push_back(p.name + ".csv.partial");
  }
  return names;
}

void PortLogger::record(double time) {
  if (failed_.load(std::memory_order_acquire)) throw RunError(error_);
  std::uint64_t h = head_.load(std::memory_order_relaxed);
  while (h - tail_.load(std::memory_order_acquire) >= rows_) std::this_thread::yield();
  double* row = &ring_[(h % rows_) * row_width_];
  row[0] = time;
  for (const auto& f : files_) f.port->type->write(f.port->value, row + f.offset);
  head_.store(h + 1, std::memory_order_release);
  if ((h & 63) == 0) cv_.notify_one();
}

void PortLogger::writer() {
  char buf[64];
  while (true) {
    std::uint64_t t = tail_.load(std::memory_order_relaxed);
    std::uint64_t h = head_.load(std::memory_order_acquire);
    if (t == h) {
      if (done_.load(std::memory_order_acquire) && head_.load(std::memory_order_acquire) == t)
        break;
      std::unique_lock<std::mutex> lock(m_);
      cv_.wait_for(lock, std::chrono::milliseconds(5));
      continue;
    }
    for (; t < h; ++t) {
      const double* row = &ring_[(t % rows_) * row_width_];
      for (const auto& f : files_) {
        if (failed_.load(std::memory_order_relaxed)) break;  // rows are consumed, not written
        auto r = std::to_chars(buf, buf + sizeof buf, row[0]);
        bool ok = std::fwrite(buf, 1, r.ptr - buf, f.f) == static_cast<size_t>(r.ptr - buf);
        for (size_t c = 0; ok && c < f.width; ++c) {
          buf[0] = ',';
          r = std::to_chars(buf + 1, buf + sizeof buf, row[f.offset + c]);
          ok = std::fwrite(buf, 1, r.ptr - buf, f.f) == static_cast<size_t>(r.ptr - buf);
        }
        if (ok) ok = std::fputc('\n', f.f) != EOF;
        if (!ok) {
          error_ = "--log: cannot write " + f.tmp + ": " + std::strerror(errno) + " (logs left as .partial)";
          failed_.store(true, std::memory_order_release);
        }
      }
      tail_.store(t + 1, std::memory_order_release);
    }
  }
}

void PortLogger::finish() {
  if (finished_) return;
  finished_ = true;
  if (thread_.joinable()) {
    done_.store(true, std::memory_order_release);
    cv_.notify_one();
    thread_.join();
  }
  std::string error = failed_.load() ? error_ : "";
  for (auto& f : files_) {
    if (!error.empty()) {
      std::fclose(f.f);
      continue;
    }
    try {
      commit_file(f.f, f.tmp, f.path, "--log");
    } catch (const RunError& e) {
      error = std::string(e.what()) + " (logs left as .partial)";
    }
  }
  files_.clear();
  if (!error.empty()) throw RunError(error);
}

}  // namespace wbc
