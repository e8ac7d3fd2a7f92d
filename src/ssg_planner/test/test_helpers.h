#pragma once
// Helpers shared by the core tests: temporary files and the project's folders.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace ssg_test
{
inline std::string top()
{
  return SSG_TOP;
}
inline std::string robotsDir()
{
  return top() + "/config/robots";
}
inline std::string scenesDir()
{
  return top() + "/config/scenes";
}

/// A folder of its own per test process, removed at exit.
inline std::string tempDir()
{
  static std::string dir = [] {
    std::string d = (std::filesystem::temp_directory_path() / ("ssg_test_" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(std::filesystem::temp_directory_path() / ("ssg_test_" + std::to_string(::getpid())),
                                  ec);
    });
    return d;
  }();
  return dir;
}

inline std::string writeFile(const std::string& name, const std::string& text)
{
  const std::string path = tempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}
}  // namespace ssg_test
