#pragma once
// Encodes raw RGB frames with Debian's ffmpeg, fed through a pipe: an H.264 MP4 (yuv420p, plays
// everywhere) or one PNG. The file appears only when ffmpeg has finished it (written to a
// temporary name beside it, then renamed): never a truncated video next to exit 0.

#include <sys/types.h>

#include <string>

namespace wbc::render {

class FfmpegWriter {
 public:
  enum class Format { Mp4, Png };
  FfmpegWriter(const std::string& file, Format format, int width, int height, double fps);
  ~FfmpegWriter();  // an unfinished writer kills ffmpeg and removes the temporary file
  FfmpegWriter(const FfmpegWriter&) = delete;
  FfmpegWriter& operator=(const FfmpegWriter&) = delete;

  void write(const unsigned char* rgb);  // one frame, width × height × 3, top row first
  void finish();                         // waits for ffmpeg, renames; throws with its error

 private:
  std::string file_, tmp_, err_file_;
  size_t frame_bytes_ = 0;
  int fd_ = -1;
  pid_t pid_ = -1;
};

}  // namespace wbc::render
