#pragma once
// The fuzzer's input written to a file, for the readers that take a path: true when written.
#include <cstdint>
#include <cstdio>
#include <string>

inline bool write_fuzz_input(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  return true;
}
