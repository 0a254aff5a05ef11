// CSV files: the table a run writes (a header row of names with their
// units, rows of numbers), and the one reader of the program (libcsv).
#pragma once

#include <cstddef>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace rockfill::cases
{
  /// A table of numbers with a header row of names (units in the names).
  class CsvTable
  {
  public:
    explicit CsvTable(std::vector<std::string> columns)
        : columns_(std::move(columns))
    {
    }

    /// Appends a row (as many values as columns).
    void
    add_row(std::vector<double> row);

    std::size_t
    n_rows() const
    {
      return rows_.size();
    }

    const std::vector<std::string> &
    columns() const
    {
      return columns_;
    }

    const std::vector<std::vector<double>> &
    rows() const
    {
      return rows_;
    }

    /// The header row, then every row: numbers with 10 significant
    /// digits, "nan" for a non-finite value.
    void
    write(std::ostream &out) const;

  private:
    std::vector<std::string>         columns_;
    std::vector<std::vector<double>> rows_;
  };

  /**
   * @brief A CSV file as read: the header row's names and the cells of the
   * rows below it, as text, with the line each row starts on.
   *
   * read_csv() accepts RFC 4180 files: fields quoted with '"' (commas,
   * quotes doubled and line ends inside), a UTF-8 byte-order mark, LF or
   * CRLF line ends, blanks around unquoted fields; blank lines are
   * skipped. Throws InputError naming the file (and the line) for a file
   * that is not a regular file (a FIFO, a device), cannot be opened, is
   * empty, is not text, has a malformed quote, has no header row (a number
   * in it) or two columns of one name.
   */
  struct CsvFile
  {
    std::string                           path;
    std::vector<std::string>              columns;
    std::vector<std::vector<std::string>> rows;
    std::vector<unsigned>                 row_line; ///< 1-based

    /// The index of the column `name`, or -1.
    int
    column(const std::string &name) const;

    /// "FILE:LINE" of row r.
    std::string
    where(std::size_t r) const;

    /// The value of row r, column c: one finite decimal number (no hex, no
    /// inf or nan, no trailing text; dem::parse_finite), or InputError
    /// "FILE:LINE: 'CELL' in column 'NAME' is not a finite number".
    double
    number(std::size_t r, std::size_t c) const;
  };

  CsvFile
  read_csv(const std::string &path);
} // namespace rockfill::cases
