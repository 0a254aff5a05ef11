// Output folder, CSV tables and snapshot series.
#include <cases/io/output_folder.h>

#include <cases/input/input_error.h>

#include <dem/io/vtk_writer.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace rockfill::cases
{
  OutputFolder::OutputFolder(const std::string &path, const bool enabled)
      : path_(path)
      , enabled_(enabled)
  {
    if (!enabled_)
      return;
    std::error_code ec;
    std::filesystem::create_directories(path_, ec);
    if (ec)
      throw std::runtime_error("cannot create the output folder '" + path_ +
                               "': " + ec.message());
  }

  void
  OutputFolder::check_reusable(const std::string &path,
                               const std::string &scene_name,
                               const std::string &scene_type,
                               const bool         force)
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (force || !fs::exists(path, ec))
      return;
    if (!fs::is_directory(path, ec))
      throw InputError("output folder '" + path +
                       "' exists and is not a folder");
    if (fs::is_empty(path, ec))
      return;
    const fs::path summary = fs::path(path) / "summary.json";
    if (!fs::exists(summary, ec))
      throw InputError(
        "output folder '" + path +
        "' holds files but no summary.json (not a rockfill run's "
        "results); use --force to write into it anyway, or another "
        "--output");
    std::string name, type;
    try
      {
        std::ifstream        in(summary);
        const nlohmann::json tree = nlohmann::json::parse(in);
        const auto scene = tree.value("scene", nlohmann::json::object());
        name             = scene.value("name", std::string());
        type             = scene.value("type", std::string());
      }
    catch (const std::exception &)
      {
        throw InputError("output folder '" + path +
                         "': its summary.json cannot be read; use --force to "
                         "overwrite the folder, or another --output");
      }
    if (name != scene_name || type != scene_type)
      throw InputError(
        "output folder '" + path + "' holds the results of scene '" + name +
        "' (type " + type + "), not of '" + scene_name + "' (type " +
        scene_type + "); use --force to overwrite them, or another --output");
  }

  void
  OutputFolder::clear_earlier_results()
  {
    namespace fs = std::filesystem;
    if (!enabled_)
      return;
    static const char *kinds[] = {
      ".csv", ".vtu", ".pvd", ".png", ".gp", ".tmp", ".ckpt"};
    std::error_code ec;
    for (const auto &e : fs::directory_iterator(path_, ec))
      {
        if (!e.is_regular_file())
          continue;
        const std::string ext  = e.path().extension().string();
        bool              kind = e.path().filename() == "summary.json";
        for (const char *k : kinds)
          kind = kind || ext == k;
        if (kind)
          fs::remove(e.path(), ec);
      }
  }

  std::string
  OutputFolder::file(const std::string &name) const
  {
    return (std::filesystem::path(path_) / name).string();
  }

  void
  OutputFolder::write(const std::string                         &name,
                      const std::function<void(std::ostream &)> &writer)
  {
    if (!enabled_)
      return;
    const std::string final_path = file(name);
    const std::string tmp_path   = final_path + ".tmp";
    // a temporary that is not complete is removed: a failed write (full
    // disk, file-size limit) leaves neither it nor a file that looks whole
    std::error_code ec;
    try
      {
        std::ofstream out(tmp_path, std::ios::binary);
        if (!out)
          throw std::runtime_error("cannot write '" + tmp_path + "'");
        writer(out);
        out.close(); // the last buffer reaches the disk here
        if (!out)
          throw std::runtime_error("error while writing '" + tmp_path +
                                   "' (disk full or file too large?)");
      }
    catch (...)
      {
        std::filesystem::remove(tmp_path, ec);
        throw;
      }
    if (before_rename)
      before_rename(name); // a test's stop point (cases/run/run_hooks.h)
    std::filesystem::rename(tmp_path, final_path, ec);
    if (ec)
      {
        const std::string reason = ec.message();
        std::filesystem::remove(tmp_path, ec);
        throw std::runtime_error("cannot rename '" + tmp_path + "': " + reason);
      }
    add_written(name);
  }

  void
  OutputFolder::remove_temporaries()
  {
    namespace fs = std::filesystem;
    if (!enabled_)
      return;
    std::error_code ec;
    for (const auto &e : fs::directory_iterator(path_, ec))
      if (e.is_regular_file(ec) && e.path().extension() == ".tmp")
        fs::remove(e.path(), ec);
  }

  void
  require_folder_name(const std::string &name, const std::string &what)
  {
    bool ok = !name.empty() && name.size() <= 100 && name.front() != '.';
    for (const char c : name)
      ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                  (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.');
    if (ok)
      return;
    std::string shown; // the value on one line, whatever it holds
    for (const char c : name)
      shown += static_cast<unsigned char>(c) < 0x20 ? '?' : c;
    throw InputError(what + " = '" + shown +
                     "' cannot name the output folder results/<name>: "
                     "allowed are 1 to 100 ASCII letters, digits, '-', '_' "
                     "and '.', not starting with '.'");
  }

  void
  OutputFolder::add_written(const std::string &name)
  {
    for (const auto &w : written_)
      if (w == name)
        return;
    written_.push_back(name);
  }

  void
  SnapshotSeries::add(OutputFolder                              &folder,
                      const double                               time,
                      const std::function<void(std::ostream &)> &vtu_writer)
  {
    char name[64];
    std::snprintf(name, sizeof name, "_%04zu.vtu", entries_.size());
    const std::string file = name_ + name;
    folder.write(file, vtu_writer);
    entries_.emplace_back(time, file);
    folder.write(name_ + ".pvd", [&](std::ostream &out) {
      rockfill::dem::write_pvd(out, entries_);
    });
  }
} // namespace rockfill::cases
