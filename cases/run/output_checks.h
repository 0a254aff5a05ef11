// The last line of defence of a run's outputs: no non-finite number and
// no physically impossible value (a void ratio <= 0, a porosity outside
// (0, 1)) in summary.json or a CSV table of a run that ends "ok".
#pragma once

#include <cases/io/csv.h>
#include <cases/io/json.h>

#include <string>
#include <vector>

namespace rockfill::cases
{
  /**
   * @brief What is wrong with the value `v` of the quantity `name` (a CSV
   * column or a summary.json key), or "" if nothing.
   *
   * Non-finite is wrong, except in the columns whose NaN the output
   * contract documents (docs/outputs.md: unbalanced_ratio while nothing
   * carries load, n_fragments without fragment tracking). By name: a
   * quantity named *void_ratio* must be > 0, one named *porosity* in (0, 1).
   */
  std::string
  impossible_value(const std::string &name, double v);

  /// The first impossible value of a table row, as "COLUMN = VALUE (why)",
  /// or "".
  std::string
  impossible_in_row(const std::vector<std::string> &columns,
                    const std::vector<double>      &row);

  /// The first impossible number in a JSON document, as "PATH = VALUE
  /// (why)" (PATH as in results/final_void_ratio), or "".
  std::string
  impossible_in_json(const Json &doc);

  /// The first impossible cell of a CSV file written by the run, as
  /// "FILE:LINE: COLUMN = VALUE (why)", or "".
  std::string
  impossible_in_csv(const std::string &path, const std::string &name);

  /**
   * @brief Throws dem::SimulationError if the row just measured (`when`,
   * e.g. "stage 3") holds an impossible value: the run stops at the stage
   * where the state became impossible instead of writing it on.
   */
  void
  require_possible_row(const std::vector<std::string> &columns,
                       const std::vector<double>      &row,
                       const std::string              &when);
} // namespace rockfill::cases
