#pragma once
// A tmpfs of a few kilobytes mounted for one test (a full disk on demand); needs root, else the
// test is skipped with a message.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace wbc::test {

struct SmallTmpfs {
  std::filesystem::path dir;
  bool mounted = false;
  // Mounts size_kb of tmpfs at a fresh directory; fill_kb of it taken by a file at once.
  bool mount(const std::string& name, int size_kb) {
    dir = std::filesystem::temp_directory_path() / ("wbc_tmpfs_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    if (::geteuid() != 0) return false;
    mounted = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + std::to_string(size_kb) + "k").c_str()) == 0;
    return mounted;
  }
  // Fills what is left but `leave` bytes.
  void fill(std::size_t leave = 0) {
    std::ofstream f(dir / "filler", std::ios::binary);
    const std::string block(1024, 'x');
    while (f.write(block.data(), block.size())) f.flush();
    f.close();
    std::filesystem::resize_file(dir / "filler", std::filesystem::file_size(dir / "filler") > leave
                                                     ? std::filesystem::file_size(dir / "filler") - leave
                                                     : 0);
  }
  ~SmallTmpfs() {
    if (mounted) ::umount2(dir.c_str(), MNT_DETACH);
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

}  // namespace wbc::test
