#include "log/port_logger.hpp"

#include <charconv>
#include <cstring>
#include <filesystem>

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
    std::string path = dir + "/" + p.name + ".csv";
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw RunError("--log: cannot write " + path + ": " + std::strerror(errno));
    std::fputs("time", f);
    for (const auto& c : cols) std::fprintf(f, ",%s", c.c_str());
    std::fputc('\n', f);
    files_.push_back({nullptr, f, row_width_, cols.size()});
    row_width_ += cols.size();
  }
  for (size_t i = 0; i < files_.size(); ++i) files_[i].port = &ports_[i];
  ring_.assign(rows_ * row_width_, 0.0);
  thread_ = std::thread([this] { writer(); });
}

PortLogger::~PortLogger() { finish(); }

void PortLogger::record(double time) {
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
        auto r = std::to_chars(buf, buf + sizeof buf, row[0]);
        std::fwrite(buf, 1, r.ptr - buf, f.f);
        for (size_t c = 0; c < f.width; ++c) {
          buf[0] = ',';
          r = std::to_chars(buf + 1, buf + sizeof buf, row[f.offset + c]);
          std::fwrite(buf, 1, r.ptr - buf, f.f);
        }
        std::fputc('\n', f.f);
      }
      tail_.store(t + 1, std::memory_order_release);
    }
  }
}

void PortLogger::finish() {
  if (!thread_.joinable()) return;
  done_.store(true, std::memory_order_release);
  cv_.notify_one();
  thread_.join();
  for (auto& f : files_) std::fclose(f.f);
}

}  // namespace wbc
