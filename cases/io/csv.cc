// CSV files: writing tables, reading files through libcsv.
#include <cases/io/csv.h>

#include <cases/input/input_error.h>

#include <dem/io/text_input.h>

#include <csv.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rockfill::cases
{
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

  int
  CsvFile::column(const std::string &name) const
  {
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == name)
        return static_cast<int>(k);
    return -1;
  }

  std::string
  CsvFile::where(const std::size_t r) const
  {
    return path + ":" + std::to_string(row_line.at(r));
  }

  namespace
  {
    /// What libcsv's callbacks build: the records and their first lines.
    struct Records
    {
      std::vector<std::vector<std::string>> rows;
      std::vector<unsigned>                 lines;
      std::vector<std::string>              current;
      unsigned                              line = 0, row_start = 0;
    };

    void
    on_field(void *text, const std::size_t n, void *data)
    {
      auto *r = static_cast<Records *>(data);
      if (r->current.empty())
        r->row_start = r->line;
      r->current.emplace_back(static_cast<const char *>(text), n);
    }

    void
    on_row(int, void *data)
    {
      auto *r = static_cast<Records *>(data);
      r->rows.push_back(std::move(r->current));
      r->lines.push_back(r->row_start);
      r->current.clear();
    }

    bool
    has_control_characters(const std::string &line)
    {
      for (const unsigned char c : line)
        if (c == 0 || (c < 32 && c != '\t' && c != '\r'))
          return true;
      return false;
    }
  } // namespace

  namespace
  {
    /// The records of a CSV text, through libcsv, line by line (each error
    /// names the line).
    Records
    parse_records(const std::string &path, const std::string &content)
    {
      struct csv_parser parser;
      csv_init(&parser, CSV_STRICT | CSV_STRICT_FINI);
      Records            records;
      std::istringstream in(content);
      std::string        text;
      while (std::getline(in, text))
        {
          ++records.line;
          if (has_control_characters(text))
            {
              csv_free(&parser);
              throw InputError(
                records.line == 1 ?
                  "CSV file '" + path + "' is not a text file" :
                  path + ":" + std::to_string(records.line) +
                    ": the line holds control characters (not a text file)");
            }
          text.push_back('\n');
          if (csv_parse(&parser,
                        text.data(),
                        text.size(),
                        on_field,
                        on_row,
                        &records) != text.size())
            {
              const std::string why = csv_strerror(csv_error(&parser));
              csv_free(&parser);
              throw InputError(path + ":" + std::to_string(records.line) +
                               ": not a CSV row (" + why + ")");
            }
        }
      const int end = csv_fini(&parser, on_field, on_row, &records);
      csv_free(&parser);
      if (end != 0)
        throw InputError(path + ":" + std::to_string(records.line) +
                         ": a quoted field is not closed");
      return records;
    }

    /// The header row names the columns: a number there means the file has
    /// no header (its first value would silently become a column name), and
    /// two columns of one name would make `--column NAME` ambiguous.
    void
    check_header(const std::string              &path,
                 const std::vector<std::string> &names,
                 const unsigned                  line)
    {
      const std::string        where = path + ":" + std::to_string(line);
      std::vector<std::string> errors;
      for (std::size_t k = 0; k < names.size(); ++k)
        {
          const auto        b = names[k].find_first_not_of(" \t");
          const auto        e = names[k].find_last_not_of(" \t");
          const std::string name =
            b == std::string::npos ? "" : names[k].substr(b, e - b + 1);
          if (dem::parse_finite(name) || name == "inf" || name == "nan")
            {
              errors.push_back("CSV file '" + path +
                               "' has no header line: line " +
                               std::to_string(line) + " holds '" + name +
                               "' (column " + std::to_string(k + 1) +
                               "), a number, where a column name is "
                               "expected; the first row must name the "
                               "columns");
              break;
            }
          for (std::size_t j = 0; j < k; ++j)
            if (names[j] == names[k])
              errors.push_back(where + ": columns " + std::to_string(j + 1) +
                               " and " + std::to_string(k + 1) +
                               " are both named '" + names[k] +
                               "'; column names must be unique");
        }
      if (!errors.empty())
        throw InputError(errors);
    }
  } // namespace

  CsvFile
  read_csv(const std::string &path)
  {
    // a FIFO or device is refused before it is opened; a byte-order mark is
    // dropped
    std::string content;
    try
      {
        content = dem::read_text_file(path, "CSV file");
      }
    catch (const dem::InputFileError &e)
      {
        throw InputError(e.what());
      }
    Records records = parse_records(path, content);
    if (records.rows.empty())
      throw InputError("CSV file '" + path +
                       "' is empty (a header row is expected)");
    check_header(path, records.rows.front(), records.lines.front());
    CsvFile f;
    f.path    = path;
    f.columns = std::move(records.rows.front());
    f.rows.assign(std::make_move_iterator(records.rows.begin() + 1),
                  std::make_move_iterator(records.rows.end()));
    f.row_line.assign(records.lines.begin() + 1, records.lines.end());
    return f;
  }

  double
  CsvFile::number(const std::size_t r, const std::size_t c) const
  {
    const std::string &cell = rows.at(r).at(c);
    if (const auto x = dem::parse_finite(cell))
      return *x;
    throw InputError(where(r) + ": '" + cell + "' in column '" + columns.at(c) +
                     "' is not a finite number");
  }
} // namespace rockfill::cases
