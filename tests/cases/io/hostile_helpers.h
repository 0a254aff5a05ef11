// Checks shared by the tests of hostile input text and of write faults:
// whether a marker file was created anywhere, whether a PNG is complete.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace rockfill::testing
{
  /// Every file under `root` whose name starts with "PWNED": a command
  /// from input text ran (the hostile texts all `touch PWNED...`).
  inline std::vector<std::string>
  markers_under(const std::string &root)
  {
    std::vector<std::string> found;
    std::error_code          ec;
    for (auto it = std::filesystem::recursive_directory_iterator(root, ec);
         it != std::filesystem::recursive_directory_iterator();
         it.increment(ec))
      if (it->path().filename().string().rfind("PWNED", 0) == 0)
        found.push_back(it->path().string());
    return found;
  }

  /// Every file under `root` with the extension `ext` (".tmp", ".png").
  inline std::vector<std::string>
  files_with_extension(const std::string &root, const std::string &ext)
  {
    std::vector<std::string> found;
    std::error_code          ec;
    for (auto it = std::filesystem::recursive_directory_iterator(root, ec);
         it != std::filesystem::recursive_directory_iterator();
         it.increment(ec))
      if (it->path().extension() == ext)
        found.push_back(it->path().string());
    return found;
  }

  /// The PNG signature first and the IEND chunk last (PNG spec, 5.2/11.2.5).
  inline bool
  png_is_complete(const std::string &path)
  {
    std::ifstream in(path, std::ios::binary);
    std::string   head(8, '\0'), tail(12, '\0');
    if (!in.read(head.data(), 8) || head != std::string("\x89PNG\r\n\x1a\n", 8))
      return false;
    in.seekg(-12, std::ios::end);
    return in.read(tail.data(), 12) &&
           tail == std::string("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  }
} // namespace rockfill::testing
