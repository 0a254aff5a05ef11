// PNG plots of CSV curves through gnuplot (Debian package gnuplot-nox).
#pragma once

#include <cases/io/output_folder.h>

#include <string>
#include <vector>

namespace rockfill::cases
{
  /// One line of a plot: columns of a CSV file in the output folder.
  struct PlotSeries
  {
    std::string csv;      ///< file name in the output folder
    std::string x_column; ///< header name
    std::string y_column;
    std::string label;
    std::string style = "lines"; ///< gnuplot style: lines, points, ...
  };

  struct PlotSpec
  {
    std::string             png; ///< file name in the output folder
    std::string             title, x_label, y_label;
    std::vector<PlotSeries> series;
    bool                    log_x = false, log_y = false;
  };

  /**
   * @brief `text` as a single-quoted gnuplot string: ' shown as U+2019, control
   * characters (a newline would end the command) made blanks. gnuplot
   * expands neither backticks nor escapes in such a string, so text from
   * an input file is only ever data. Never put such text into a
   * double-quoted gnuplot string.
   */
  std::string
  gnuplot_string(const std::string &text);

  /**
   * @brief Writes SPEC.png (and the gnuplot script beside it, so that a
   * user can restyle the plot) into the folder. Returns false, with the
   * reason in `message`, if gnuplot is not installed or fails (exit
   * status not 0; no PNG is left): a run does not fail for a missing
   * plot. A PNG without its IEND chunk is a failed write (gnuplot exits 0
   * on a full disk): removed, and std::runtime_error thrown, as
   * OutputFolder::write() does. gnuplot runs without a shell, in the
   * folder.
   */
  bool
  make_plot(OutputFolder &folder, const PlotSpec &spec, std::string &message);

  /**
   * @brief A plot from gnuplot commands of one's own (after the terminal,
   * output and datafile settings), e.g. force chains drawn with
   * `with vectors nohead lw variable`. Same contract as make_plot().
   */
  bool
  make_custom_plot(OutputFolder      &folder,
                   const std::string &png,
                   const std::string &commands,
                   std::string       &message);
} // namespace rockfill::cases
