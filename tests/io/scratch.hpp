#pragma once
// A per-process scratch folder under the system temporary folder, removed when the test program exits.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace fluidbed::test {

inline std::filesystem::path scratch(const std::string& name) {
  struct Folder {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("fluidbed_test_" + std::to_string(::getpid()));
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static Folder folder;
  std::filesystem::create_directories(folder.path);
  return folder.path / name;
}

}  // namespace fluidbed::test
