// Scene files: statements, overrides, validation against the declared
// parameters with one line per error.
#include <cases/input/scene_file.h>

#include <cases/input/parameter_binding.h>

#include <dem/io/text_input.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>

namespace rockfill::cases
{
  std::string
  Assignment::path() const
  {
    std::string p;
    for (const auto &s : subsections)
      p += s + "/";
    return p + name;
  }

  namespace
  {
    std::string
    trim(const std::string &s)
    {
      const auto b = s.find_first_not_of(" \t\r\n");
      if (b == std::string::npos)
        return "";
      const auto e = s.find_last_not_of(" \t\r\n");
      return s.substr(b, e - b + 1);
    }

    /// trims and collapses runs of blanks to one space, as deal.II does
    std::string
    normalise(const std::string &s)
    {
      std::string out;
      bool        blank = false;
      for (const char c : trim(s))
        {
          if (c == ' ' || c == '\t')
            {
              blank = true;
              continue;
            }
          if (blank && !out.empty())
            out.push_back(' ');
          blank = false;
          out.push_back(c);
        }
      return out;
    }

    std::string
    lower(std::string s)
    {
      std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) {
        return std::tolower(c);
      });
      return s;
    }

    /// first word of a statement and the rest
    std::pair<std::string, std::string>
    split_keyword(const std::string &line)
    {
      const auto sp = line.find_first_of(" \t");
      if (sp == std::string::npos)
        return {lower(line), ""};
      return {lower(line.substr(0, sp)), trim(line.substr(sp + 1))};
    }

    bool
    looks_binary(const std::string &text)
    {
      std::size_t odd = 0;
      for (const unsigned char c : text)
        {
          if (c == 0)
            return true;
          if (c < 32 && c != '\n' && c != '\r' && c != '\t')
            ++odd;
        }
      return odd > 0;
    }
  } // namespace

  namespace
  {
    /// The text of a scene file (InputError if unreadable or not text).
    std::string
    scene_file_text(const std::string &path)
    {
      // a FIFO or device is refused before it is opened (it would block or
      // never end); a UTF-8 byte-order mark, as some editors write, is dropped
      std::string text;
      try
        {
          text = dem::read_text_file(path, "scene file");
        }
      catch (const dem::InputFileError &e)
        {
          throw InputError(e.what());
        }
      if (looks_binary(text))
        throw InputError("scene file '" + path +
                         "' is not a text file (it holds control characters)");
      return text;
    }

    /// The statement that starts with `raw`: continuation lines joined
    /// (`line_no` counts them), the comment removed, trimmed.
    std::string
    statement_text(std::istream      &lines,
                   const std::string &raw,
                   unsigned          &line_no)
    {
      // continuation lines: a trailing backslash joins the next line
      std::string line = raw;
      while (!trim(line).empty() && trim(line).back() == '\\')
        {
          line = trim(line);
          line.pop_back();
          std::string next;
          if (!std::getline(lines, next))
            break;
          ++line_no;
          line += " " + next;
        }
      const auto hash = line.find('#');
      if (hash != std::string::npos)
        line = line.substr(0, hash);
      return trim(line);
    }

    /// The statements of a scene file, one at a time, and their errors.
    class SceneFileReader
    {
    public:
      explicit SceneFileReader(const std::string &path)
          : path_(path)
      {
      }

      void
      statement(const std::string &line, const unsigned first_line)
      {
        const std::string where    = path_ + ":" + std::to_string(first_line);
        const auto [keyword, rest] = split_keyword(line);
        if (keyword == "subsection")
          open_subsection(rest, where, first_line);
        else if (keyword == "end")
          close_subsection(rest, where);
        else if (keyword == "set")
          add_assignment(line, rest, where);
        else
          errors_.push_back(where +
                            ": expected 'subsection', 'end' or 'set', "
                            "found '" +
                            line + "'");
      }

      /// The assignments; InputError with every error of the file.
      std::vector<Assignment>
      finish()
      {
        for (const auto &o : open_)
          errors_.push_back(path_ + ":" + std::to_string(o.second) +
                            ": subsection '" + o.first + "' has no 'end'");
        if (out_.empty() && errors_.empty())
          errors_.push_back("scene file '" + path_ +
                            "' sets no parameter (empty or comments only)");
        if (!errors_.empty())
          throw InputError(errors_);
        return out_;
      }

    private:
      void
      open_subsection(const std::string &rest,
                      const std::string &where,
                      const unsigned     first_line)
      {
        if (rest.empty())
          errors_.push_back(where + ": 'subsection' needs a name");
        else
          open_.emplace_back(normalise(rest), first_line);
      }

      void
      close_subsection(const std::string &rest, const std::string &where)
      {
        if (!rest.empty())
          errors_.push_back(where + ": unexpected text after 'end': '" + rest +
                            "'");
        if (open_.empty())
          errors_.push_back(where + ": 'end' without an open subsection");
        else
          open_.pop_back();
      }

      void
      add_assignment(const std::string &line,
                     const std::string &rest,
                     const std::string &where)
      {
        const auto eq = rest.find('=');
        if (eq == std::string::npos)
          {
            errors_.push_back(where + ": 'set' needs 'NAME = VALUE', found '" +
                              line + "'");
            return;
          }
        Assignment a;
        for (const auto &o : open_)
          a.subsections.push_back(o.first);
        a.name   = normalise(rest.substr(0, eq));
        a.value  = trim(rest.substr(eq + 1));
        a.origin = where;
        if (a.name.empty())
          errors_.push_back(where + ": 'set' without a parameter name");
        else
          out_.push_back(a);
      }

      std::string              path_;
      std::vector<Assignment>  out_;
      std::vector<std::string> errors_;
      /// open subsections and the lines that opened them
      std::vector<std::pair<std::string, unsigned>> open_;
    };
  } // namespace

  std::vector<Assignment>
  read_scene_file(const std::string &path)
  {
    std::istringstream lines(scene_file_text(path));
    SceneFileReader    reader(path);
    std::string        raw;
    unsigned           line_no = 0;
    while (std::getline(lines, raw))
      {
        ++line_no;
        const unsigned    first_line = line_no;
        const std::string line       = statement_text(lines, raw, line_no);
        if (!line.empty())
          reader.statement(line, first_line);
      }
    return reader.finish();
  }

  Assignment
  parse_override(const std::string &text)
  {
    const auto eq = text.find('=');
    if (eq == std::string::npos)
      throw InputError("--set '" + text +
                       "': expected \"subsection/parameter=value\"");
    std::string              key = text.substr(0, eq);
    Assignment               a;
    std::istringstream       parts(key);
    std::string              part;
    std::vector<std::string> names;
    while (std::getline(parts, part, '/'))
      names.push_back(normalise(part));
    if (names.empty() || names.back().empty())
      throw InputError("--set '" + text + "': no parameter name before '='");
    a.name = names.back();
    names.pop_back();
    for (const auto &n : names)
      {
        if (n.empty())
          throw InputError("--set '" + text + "': empty subsection name");
        a.subsections.push_back(n);
      }
    a.value  = trim(text.substr(eq + 1));
    a.origin = "--set";
    return a;
  }

  std::string
  assigned_value(const std::vector<Assignment> &assignments,
                 const std::string             &path,
                 const std::string             &fallback)
  {
    std::string v = fallback;
    for (const auto &a : assignments)
      if (a.path() == path)
        v = a.value;
    return v;
  }

  namespace
  {
    /// An entry of deal.II's JSON description (a subsection otherwise).
    bool
    is_entry(const nlohmann::ordered_json &node)
    {
      return node.is_object() && node.contains("pattern_description") &&
             node.contains("value");
    }

    /// Declared entries (path -> pattern description) and subsections,
    /// read from the parameter handler's own JSON description.
    struct Declared
    {
      std::map<std::string, std::string> entries;
      std::map<std::string, bool>        subsections;

      explicit Declared(const dealii::ParameterHandler &prm)
      {
        std::stringstream json;
        prm.print_parameters(json, dealii::ParameterHandler::JSON);
        walk(nlohmann::ordered_json::parse(json), "");
      }

      void
      walk(const nlohmann::ordered_json &node, const std::string &prefix)
      {
        for (const auto &[key, child] : node.items())
          {
            const std::string p = prefix.empty() ? key : prefix + "/" + key;
            if (is_entry(child))
              entries[p] = child["pattern_description"].get<std::string>();
            else
              {
                subsections[p] = true;
                walk(child, p);
              }
          }
      }
    };
  } // namespace

  void
  apply_assignments(dealii::ParameterHandler      &prm,
                    const std::vector<Assignment> &assignments)
  {
    const Declared           declared(prm);
    std::vector<std::string> errors;
    for (const auto &a : assignments)
      {
        std::string prefix;
        bool        ok = true;
        for (const auto &s : a.subsections)
          {
            prefix = prefix.empty() ? s : prefix + "/" + s;
            if (!declared.subsections.count(prefix))
              {
                errors.push_back(a.origin + ": unknown subsection '" + prefix +
                                 "' (see 'rockfill print-parameters')");
                ok = false;
                break;
              }
          }
        if (!ok)
          continue;
        const auto entry = declared.entries.find(a.path());
        if (entry == declared.entries.end())
          {
            errors.push_back(a.origin + ": unknown parameter '" + a.path() +
                             "' (see 'rockfill print-parameters')");
            continue;
          }
        for (const auto &s : a.subsections)
          prm.enter_subsection(s);
        try
          {
            prm.set(a.name, a.value);
          }
        catch (const ParameterValueError &e)
          {
            // the pattern matched, the value is no sound number: say why
            errors.push_back(a.origin + ": parameter '" + a.path() + "' = '" +
                             a.value + "' is not allowed; allowed: " +
                             entry->second + " (" + e.what() + ")");
          }
        catch (const std::exception &)
          {
            errors.push_back(a.origin + ": parameter '" + a.path() + "' = '" +
                             a.value +
                             "' is not allowed; allowed: " + entry->second);
          }
        for (std::size_t k = 0; k < a.subsections.size(); ++k)
          prm.leave_subsection();
      }
    if (!errors.empty())
      throw InputError(errors);
  }

  namespace
  {
    /// documentation text wrapped into '# ' comment lines
    void
    comment(std::ostream      &out,
            const std::string &indent,
            const std::string &text)
    {
      std::istringstream words(text);
      std::string        word, line;
      while (words >> word)
        {
          if (!line.empty() && indent.size() + line.size() + word.size() > 76)
            {
              out << indent << "# " << line << "\n";
              line.clear();
            }
          line += (line.empty() ? "" : " ") + word;
        }
      if (!line.empty())
        out << indent << "# " << line << "\n";
    }

    void
    print_node(std::ostream                 &out,
               const nlohmann::ordered_json &node,
               const std::string            &indent)
    {
      for (const auto &[key, child] : node.items())
        {
          if (is_entry(child))
            {
              comment(out, indent, child["documentation"].get<std::string>());
              out << indent << "#   default: "
                  << child["default_value"].get<std::string>() << "   allowed: "
                  << child["pattern_description"].get<std::string>() << "\n"
                  << indent << "set " << key << " = "
                  << child["value"].get<std::string>() << "\n\n";
            }
          else
            {
              out << indent << "subsection " << key << "\n\n";
              print_node(out, child, indent + "  ");
              out << indent << "end\n\n";
            }
        }
    }
  } // namespace

  void
  print_documented_parameters(const dealii::ParameterHandler &prm,
                              std::ostream                   &out)
  {
    std::stringstream json;
    prm.print_parameters(json,
                         static_cast<dealii::ParameterHandler::OutputStyle>(
                           dealii::ParameterHandler::JSON |
                           dealii::ParameterHandler::KeepDeclarationOrder));
    print_node(out, nlohmann::ordered_json::parse(json), "");
  }

  std::string
  parameters_as_json(const dealii::ParameterHandler &prm)
  {
    std::stringstream s;
    prm.print_parameters(s, dealii::ParameterHandler::ShortJSON);
    return trim(s.str());
  }
} // namespace rockfill::cases
