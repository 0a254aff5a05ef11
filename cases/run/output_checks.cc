// The final scan of a run's outputs (cases/run/output_checks.h).
#include <cases/run/output_checks.h>

#include <dem/solver/simulation.h>

#include <cmath>
#include <cstdlib>
#include <optional>
#include <set>
#include <sstream>

namespace rockfill::cases
{
  namespace
  {
    /// the quantities whose NaN means "not measured" (docs/outputs.md)
    bool
    may_be_nan(const std::string &name)
    {
      static const std::set<std::string> documented = {"unbalanced_ratio",
                                                       "n_fragments"};
      return documented.count(name) > 0;
    }

    bool
    names(const std::string &name, const char *what)
    {
      return name.find(what) != std::string::npos;
    }

    std::string
    described(const std::string &name, const double v, const std::string &why)
    {
      std::ostringstream s;
      s.precision(6);
      s << name << " = " << v << " (" << why << ")";
      return s.str();
    }

    /// the cell as a number ("nan" as CsvTable::write() writes a
    /// non-finite value); none for a text cell (a name column)
    std::optional<double>
    cell_value(const std::string &cell)
    {
      char        *end = nullptr;
      const double v   = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || *end != '\0')
        return std::nullopt;
      return v;
    }

    void
    scan(const Json &j, const std::string &path, std::string &found)
    {
      if (!found.empty())
        return;
      if (j.is_object())
        for (auto it = j.begin(); it != j.end() && found.empty(); ++it)
          scan(*it, path.empty() ? it.key() : path + "/" + it.key(), found);
      else if (j.is_array())
        for (std::size_t k = 0; k < j.size() && found.empty(); ++k)
          scan(j[k], path + "/" + std::to_string(k), found);
      else if (j.is_number())
        {
          // the key decides the bounds; the path names the place
          const std::string key  = path.substr(path.find_last_of('/') + 1);
          const std::string what = impossible_value(key, j.get<double>());
          if (!what.empty())
            found = path + ": " + what;
        }
    }
  } // namespace

  std::string
  impossible_value(const std::string &name, const double v)
  {
    // (in memory the unbalanced ratio is infinite, in the CSV "nan")
    if (!std::isfinite(v) && may_be_nan(name))
      return "";
    if (!std::isfinite(v))
      return described(name, v, "not finite");
    if (names(name, "void_ratio") && !(v > 0.0))
      return described(name, v, "a void ratio must be > 0");
    if (names(name, "porosity") && !(v > 0.0 && v < 1.0))
      return described(name, v, "a porosity must be in (0, 1)");
    return "";
  }

  std::string
  impossible_in_row(const std::vector<std::string> &columns,
                    const std::vector<double>      &row)
  {
    for (std::size_t c = 0; c < columns.size() && c < row.size(); ++c)
      {
        const std::string what = impossible_value(columns[c], row[c]);
        if (!what.empty())
          return what;
      }
    return "";
  }

  std::string
  impossible_in_json(const Json &doc)
  {
    std::string found;
    scan(doc, "", found);
    return found;
  }

  std::string
  impossible_in_csv(const std::string &path, const std::string &name)
  {
    const CsvFile f = read_csv(path);
    for (std::size_t r = 0; r < f.rows.size(); ++r)
      for (std::size_t c = 0; c < f.columns.size() && c < f.rows[r].size(); ++c)
        {
          const auto v = cell_value(f.rows[r][c]);
          if (!v)
            continue;
          const std::string what = impossible_value(f.columns[c], *v);
          if (!what.empty())
            return name + ":" + std::to_string(f.row_line[r]) + ": " + what;
        }
    return "";
  }

  void
  require_possible_row(const std::vector<std::string> &columns,
                       const std::vector<double>      &row,
                       const std::string              &when)
  {
    const std::string what = impossible_in_row(columns, row);
    if (!what.empty())
      throw dem::SimulationError(
        "impossible state " + when + ": " + what +
        "; the contacts cannot hold the grains apart (stiffness too low or "
        "not finite, or a time step too coarse for the stage)");
  }
} // namespace rockfill::cases
