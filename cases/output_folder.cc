// Output folder, CSV tables and snapshot series.
#include "output_folder.h"

#include <dem/vtk_writer.h>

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
    {
      std::ofstream out(tmp_path);
      if (!out)
        throw std::runtime_error("cannot write '" + tmp_path + "'");
      writer(out);
      out.flush();
      if (!out)
        throw std::runtime_error("error while writing '" + tmp_path + "'");
    }
    std::error_code ec;
    std::filesystem::rename(tmp_path, final_path, ec);
    if (ec)
      throw std::runtime_error("cannot rename '" + tmp_path + "': " +
                               ec.message());
    add_written(name);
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
  CsvTable::add_row(std::vector<double> row)
  {
    if (row.size() != columns_.size())
      throw std::logic_error("CSV row has the wrong number of columns");
    rows_.push_back(std::move(row));
  }

  void
  CsvTable::write(std::ostream &out) const
  {
    for (std::size_t c = 0; c < columns_.size(); ++c)
      out << columns_[c] << (c + 1 < columns_.size() ? "," : "\n");
    char buf[32];
    for (const auto &row : rows_)
      for (std::size_t c = 0; c < row.size(); ++c)
        {
          if (std::isfinite(row[c]))
            std::snprintf(buf, sizeof buf, "%.10g", row[c]);
          else
            std::snprintf(buf, sizeof buf, "nan");
          out << buf << (c + 1 < row.size() ? "," : "\n");
        }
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
