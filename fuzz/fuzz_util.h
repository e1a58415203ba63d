// What the fuzz targets share: the input written to a per-process scratch file, since the
// parsers under test read files as frdp does.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace frdp::fuzz {

/// Writes the input to `<tmp>/frdp-fuzz-<tag>-<pid>/<name>` and returns that path.
inline std::string WriteInput(const std::uint8_t* data, std::size_t size, const std::string& tag,
                              const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("frdp-fuzz-" + tag + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace frdp::fuzz
