#include "ffmpeg_writer.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace wbc::render {

FfmpegWriter::FfmpegWriter(const std::string& file, Format format, int width, int height, double fps)
    : file_(file), frame_bytes_(static_cast<size_t>(width) * height * 3) {
  const auto dir = std::filesystem::path(file).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw std::runtime_error("-o " + file + ": directory '" + dir.string() + "' does not exist");
  tmp_ = file + ".partial";
  err_file_ = file + ".ffmpeg.log";
  char size[32], rate[32];
  std::snprintf(size, sizeof size, "%dx%d", width, height);
  std::snprintf(rate, sizeof rate, "%g", fps);
  std::vector<std::string> args = {"ffmpeg", "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size, "-r", rate, "-i", "-"};
  if (format == Format::Mp4)
    for (const char* a : {"-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-pix_fmt", "yuv420p",
                          "-movflags", "+faststart", "-f", "mp4"})
      args.push_back(a);
  else
    for (const char* a : {"-frames:v", "1", "-c:v", "png", "-f", "image2"}) args.push_back(a);
  args.push_back(tmp_);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int pipefd[2];
  if (::pipe2(pipefd, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const int err = ::open(err_file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (err < 0) {
    ::close(pipefd[0]);
    ::close(pipefd[1]);
    throw std::runtime_error("-o " + file + ": cannot write beside it (" + std::strerror(errno) + ")");
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, pipefd[0], 0);
  posix_spawn_file_actions_adddup2(&fa, err, 2);
  posix_spawn_file_actions_adddup2(&fa, err, 1);
  const int rc = posix_spawnp(&pid_, "ffmpeg", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(pipefd[0]);
  ::close(err);
  if (rc != 0) {
    ::close(pipefd[1]);
    pid_ = -1;
    std::filesystem::remove(err_file_);
    throw std::runtime_error(std::string("cannot run ffmpeg (") + std::strerror(rc) + "): install Debian's ffmpeg");
  }
  fd_ = pipefd[1];
}

FfmpegWriter::~FfmpegWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  std::error_code ec;
  if (!tmp_.empty()) std::filesystem::remove(tmp_, ec);
  if (!err_file_.empty()) std::filesystem::remove(err_file_, ec);
}

void FfmpegWriter::write(const unsigned char* rgb) {
  size_t done = 0;
  while (done < frame_bytes_) {
    const ssize_t n = ::write(fd_, rgb + done, frame_bytes_ - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      finish();  // reports ffmpeg's own message
      throw std::runtime_error("ffmpeg stopped reading frames for " + file_);
    }
    done += static_cast<size_t>(n);
  }
}

void FfmpegWriter::finish() {
  if (pid_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  std::ifstream in(err_file_);
  std::string message, line;
  while (std::getline(in, line))
    if (!line.empty()) message = line;  // ffmpeg's last word
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !std::filesystem::exists(tmp_))
    throw std::runtime_error("ffmpeg failed writing " + file_ + (message.empty() ? "" : ": " + message));
  std::filesystem::rename(tmp_, file_);
  std::error_code ec;
  std::filesystem::remove(err_file_, ec);
  tmp_.clear();
}

}  // namespace wbc::render
