// The column scene of the study, plot and reliability tests
// (tests/cases/data/column.prm and column.txt): five 10 mm disks in a
// column pressed by the top wall at constant speed (no chaos; a run takes a
// second).
#pragma once

#include <tests/cases/cli_helpers.h>

#include <string>

namespace rockfill::testing
{
  /// The text of the column scene file.
  inline std::string
  column_scene()
  {
    return slurp(ROCKFILL_SOURCE_DIR "/tests/cases/data/column.prm");
  }

  /// Writes column.txt and column.prm (`scene`: the column scene, or a
  /// changed copy of it) into `dir`.
  inline void
  write_column_scene(const TempDir     &dir,
                     const std::string &scene = column_scene())
  {
    dir.write("column.txt",
              slurp(ROCKFILL_SOURCE_DIR "/tests/cases/data/column.txt"));
    dir.write("column.prm", scene);
  }
} // namespace rockfill::testing
