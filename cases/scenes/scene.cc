// What every scene has: its file's folder.
#include <cases/scenes/scene.h>

#include <filesystem>

namespace rockfill::cases
{
  std::string
  SceneInfo::resolve(const std::string &path) const
  {
    const std::filesystem::path p(path);
    if (p.is_absolute() || directory.empty())
      return p.string();
    return (std::filesystem::path(directory) / p).lexically_normal().string();
  }
} // namespace rockfill::cases
