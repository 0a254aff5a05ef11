// `rockfill weibull FILE.csv`: the campaign's statistics on a user's own
// strengths.
#pragma once

#include <cases/stats/weibull.h>

#include <string>
#include <vector>

namespace rockfill::cases
{
  /**
   * @brief Reads one column of positive numbers from a CSV file with a
   * header row. Throws InputError naming file, line, column and value for
   * a missing file or column, a non-numeric, non-finite or non-positive
   * value, or fewer than 3 values. `column` empty: the file's only column,
   * or the column named sigma_f_Pa.
   */
  std::vector<double>
  read_strength_column(const std::string &path, std::string &column);

  struct WeibullCommandOptions
  {
    std::string      file, column, output;
    PlottingPosition plotting = PlottingPosition::mean_rank;
    bool             plots    = true;
    bool             force    = false; ///< write over another run's folder
    std::string      command_line;
  };

  /**
   * @brief Runs the statistics and writes weibull.json, the plot's tables,
   * weibull.png and summary.json (its folder's record, so that the folder
   * check of `rockfill run` applies: a folder holding another run's
   * results is refused without --force). Bad input: InputError, nothing
   * written.
   */
  int
  run_weibull_command(const WeibullCommandOptions &options);
} // namespace rockfill::cases
