// Default values as text: the shortest round-trip representation.
#include <cases/input/parameter_binding.h>

#include <dem/io/text_input.h>

#include <algorithm>
#include <charconv>
#include <set>

namespace rockfill::cases
{
  std::string
  default_text(const double x)
  {
    char        buf[64];
    const auto  end = std::to_chars(buf, buf + sizeof buf, x).ptr;
    std::string s(buf, end);
    // 1e+08 -> 1e8, 1e-05 -> 1e-5
    const auto e = s.find('e');
    if (e != std::string::npos)
      {
        std::string mant = s.substr(0, e), ex = s.substr(e + 1);
        const bool  neg = ex[0] == '-';
        ex              = ex.substr(ex[0] == '-' || ex[0] == '+' ? 1 : 0);
        ex.erase(0, std::min(ex.find_first_not_of('0'), ex.size() - 1));
        s = mant + "e" + (neg ? "-" : "") + ex;
      }
    return s;
  }

  std::string
  default_text(const std::vector<double> &x)
  {
    std::string s;
    for (const double v : x)
      s += (s.empty() ? "" : ", ") + default_text(v);
    return s;
  }
  namespace
  {
    std::string
    trimmed(const std::string &s)
    {
      const auto b = s.find_first_not_of(" \t");
      if (b == std::string::npos)
        return "";
      return s.substr(b, s.find_last_not_of(" \t") - b + 1);
    }

    /// The non-blank items of a list (deal.II's own split drops blanks).
    std::vector<std::string>
    items(const std::string &text, const char separator)
    {
      std::vector<std::string> out;
      std::size_t              begin = 0;
      while (begin <= text.size())
        {
          auto end = text.find(separator, begin);
          if (end == std::string::npos)
            end = text.size();
          const std::string item = trimmed(text.substr(begin, end - begin));
          if (!item.empty())
            out.push_back(item);
          begin = end + 1;
        }
      return out;
    }

    double
    strict_number(const std::string &token)
    {
      if (const auto x = dem::parse_finite(token))
        return *x;
      throw ParameterValueError("'" + token +
                                "' is not a finite decimal number");
    }
  } // namespace

  void
  check_number_text(const std::string &text)
  {
    strict_number(trimmed(text));
  }

  void
  check_list_text(const std::string &text)
  {
    for (const auto &item : items(text, ','))
      strict_number(item);
  }

  void
  check_map_text(const std::string &text)
  {
    std::set<double> keys;
    for (const auto &item : items(text, ','))
      {
        const auto colon = item.find(':');
        if (colon == std::string::npos)
          throw ParameterValueError("'" + item + "' is not 'KEY:VALUE'");
        const double key = strict_number(trimmed(item.substr(0, colon)));
        strict_number(trimmed(item.substr(colon + 1)));
        if (!keys.insert(key).second)
          throw ParameterValueError("the key " + default_text(key) +
                                    " is given twice");
      }
  }
} // namespace rockfill::cases
