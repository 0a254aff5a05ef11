// gnuplot scripts for the run's PNG plots. Text that may come from an
// input file (titles, labels, names) enters a script only as a
// single-quoted gnuplot string (no backtick or escape expansion there),
// and gnuplot runs without a shell.
#include <cases/io/external_program.h>
#include <cases/io/plot.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace rockfill::cases
{
  std::string
  gnuplot_string(const std::string &text)
  {
    std::string out = "'";
    for (const char c : text)
      {
        const auto u = static_cast<unsigned char>(c);
        if (c == '\'')
          out +=
            "\xe2\x80\x99"; // U+2019: gnuplot's '' fails at a string's start
        else if (u < 0x20 || u == 0x7f)
          out += ' '; // a newline would end the command: one line, always
        else
          out += c;
      }
    return out + "'";
  }

  namespace
  {
    /// A complete PNG: its signature first and its IEND chunk last (a
    /// write cut short by a full disk lacks the end).
    bool
    complete_png(const std::string &path)
    {
      static const std::string signature("\x89PNG\r\n\x1a\n", 8);
      static const std::string iend("\0\0\0\0IEND\xae\x42\x60\x82", 12);
      std::ifstream            in(path, std::ios::binary);
      std::string              head(8, '\0'), tail(12, '\0');
      if (!in.read(head.data(), 8) || head != signature)
        return false;
      in.seekg(-12, std::ios::end);
      return in.read(tail.data(), 12) && tail == iend;
    }

    std::string
    one_line(std::string text)
    {
      for (auto &c : text)
        if (static_cast<unsigned char>(c) < 0x20)
          c = ' ';
      while (!text.empty() && text.back() == ' ')
        text.pop_back();
      return text;
    }

    /// gnuplot on `script` in the folder; PNG.tmp renamed if complete.
    bool
    run_gnuplot(OutputFolder      &folder,
                const std::string &gnuplot,
                const std::string &script,
                const std::string &png,
                std::string       &message)
    {
      const std::string tmp = folder.file(png + ".tmp");
      const auto        r   = run_program(gnuplot, {script}, folder.path());
      std::error_code   ec;
      if (r.status != 0)
        {
          std::filesystem::remove(tmp, ec);
          message = "plot " + png + " not written: gnuplot failed (exit " +
                    "status " + std::to_string(r.status) + ") on " +
                    folder.file(script) +
                    (r.error_text.empty() ? "" : ": " + one_line(r.error_text));
          return false;
        }
      // gnuplot exits 0 when the PNG's writes failed (a full disk): the
      // run fails as for any other file it could not write
      if (!complete_png(tmp))
        {
          std::filesystem::remove(tmp, ec);
          throw std::runtime_error("error while writing '" + tmp +
                                   "': gnuplot's PNG lacks its end (disk "
                                   "full or file too large?)");
        }
      std::filesystem::rename(tmp, folder.file(png), ec);
      if (ec)
        {
          std::filesystem::remove(tmp, ec);
          message = "plot " + png + " was not written: " + ec.message();
          return false;
        }
      folder.add_written(png);
      return true;
    }
  } // namespace

  bool
  make_custom_plot(OutputFolder      &folder,
                   const std::string &png,
                   const std::string &commands,
                   std::string       &message)
  {
    if (!folder.enabled())
      return true;
    static const std::string gnuplot = find_in_path("gnuplot");
    if (gnuplot.empty())
      {
        message =
          "gnuplot not found: plots skipped (apt-get install gnuplot-nox)";
        return false;
      }
    const std::string stem   = png.substr(0, png.rfind('.'));
    const std::string script = stem + ".gp";
    folder.write(script, [&](std::ostream &out) {
      out << "# gnuplot script written by rockfill; run: gnuplot " << script
          << "\nset terminal pngcairo size 1000,650 noenhanced\n"
          << "set output " << gnuplot_string(png + ".tmp") << "\n"
          << "set datafile separator ','\n"
          << commands;
    });
    return run_gnuplot(folder, gnuplot, script, png, message);
  }

  bool
  make_plot(OutputFolder &folder, const PlotSpec &spec, std::string &message)
  {
    std::ostringstream out;
    out << "set grid\nset key top right\n"
        << "set title " << gnuplot_string(spec.title) << "\n"
        << "set xlabel " << gnuplot_string(spec.x_label) << "\n"
        << "set ylabel " << gnuplot_string(spec.y_label) << "\n";
    if (spec.log_x)
      out << "set logscale x\n";
    if (spec.log_y)
      out << "set logscale y\n";
    out << "plot ";
    for (std::size_t k = 0; k < spec.series.size(); ++k)
      {
        const auto &s = spec.series[k];
        out << gnuplot_string(s.csv) << " using " << gnuplot_string(s.x_column)
            << ":" << gnuplot_string(s.y_column) << " with " << s.style
            << " lw 2 title " << gnuplot_string(s.label)
            << (k + 1 < spec.series.size() ? ", \\\n  " : "\n");
      }
    return make_custom_plot(folder, spec.png, out.str(), message);
  }
} // namespace rockfill::cases
