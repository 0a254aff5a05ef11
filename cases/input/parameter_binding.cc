// Default values as text: the shortest round-trip representation.
#include <cases/input/parameter_binding.h>

#include <algorithm>
#include <charconv>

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
} // namespace rockfill::cases
