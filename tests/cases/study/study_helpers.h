// Study files and readers shared by the study tests.
#pragma once

#include <tests/cases/cli_helpers.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <string>

namespace rockfill::testing
{
  /// cases/crushing.prm in dir, and a study (ens.prm) of two platen
  /// speeds on it, `study_lines` added to its subsection study.
  inline void
  write_crushing_study(const TempDir &dir, const std::string &study_lines)
  {
    dir.write("crushing.prm",
              slurp(std::string(ROCKFILL_SOURCE_DIR) + "/cases/crushing.prm"));
    dir.write("ens.prm",
              "subsection study\n"
              "  set base scene = crushing.prm\n"
              "  set reference  = slow\n" +
                study_lines +
                "end\n"
                "subsection variant slow\n"
                "  set crushing/platen speed = 0.0125\n"
                "end\n"
                "subsection variant fast\n"
                "  set crushing/platen speed = 0.05\n"
                "end\n");
  }

  /// The number at `path` (dots) of a JSON file.
  inline double
  json_double(const std::string &file, const std::string &path)
  {
    boost::property_tree::ptree j;
    boost::property_tree::read_json(file, j);
    return j.get<double>(path);
  }
} // namespace rockfill::testing
