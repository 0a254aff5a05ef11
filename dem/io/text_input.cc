// Regular-file checks, byte-order marks and strict number parsing.
#include <dem/io/text_input.h>

#include <sys/stat.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace rockfill::dem
{
  namespace
  {
    std::string
    kind_of(const mode_t mode)
    {
      if (S_ISDIR(mode))
        return "a directory";
      if (S_ISFIFO(mode))
        return "a FIFO (named pipe)";
      if (S_ISSOCK(mode))
        return "a socket";
      if (S_ISCHR(mode) || S_ISBLK(mode))
        return "a device";
      return "not a regular file";
    }
  } // namespace

  void
  require_regular_file(const std::string   &path,
                       const std::string   &what,
                       const std::uintmax_t max_bytes)
  {
    struct stat st;
    if (path.empty())
      throw InputFileError(what + ": no file name given");
    if (::stat(path.c_str(), &st) != 0)
      throw InputFileError(what + " '" + path +
                           "' cannot be opened: " + std::strerror(errno));
    if (!S_ISREG(st.st_mode))
      throw InputFileError(what + " '" + path + "' is " + kind_of(st.st_mode) +
                           ", not a regular file");
    if (std::uintmax_t(st.st_size) > max_bytes)
      throw InputFileError(
        what + " '" + path + "' has " + std::to_string(st.st_size) +
        " bytes, more than the limit of " + std::to_string(max_bytes));
  }

  std::string_view
  without_bom(std::string_view text)
  {
    if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF")
      text.remove_prefix(3);
    return text;
  }

  std::string
  read_text_file(const std::string   &path,
                 const std::string   &what,
                 const std::uintmax_t max_bytes)
  {
    require_regular_file(path, what, max_bytes);
    std::ifstream in(path, std::ios::binary);
    if (!in)
      throw InputFileError(what + " '" + path + "' cannot be opened");
    std::ostringstream s;
    s << in.rdbuf();
    if (in.bad())
      throw InputFileError(what + " '" + path + "' cannot be read");
    return std::string(without_bom(s.str()));
  }

  std::optional<double>
  parse_finite(std::string_view token)
  {
    if (!token.empty() && token.front() == '+')
      {
        token.remove_prefix(1);
        if (!token.empty() && token.front() == '-')
          return std::nullopt;
      }
    if (token.empty() || !(std::isdigit((unsigned char)token.front()) ||
                           token.front() == '-' || token.front() == '.'))
      return std::nullopt;
    double     x   = 0.0;
    const auto res = std::from_chars(token.data(),
                                     token.data() + token.size(),
                                     x,
                                     std::chars_format::general);
    if (res.ec != std::errc() || res.ptr != token.data() + token.size() ||
        !std::isfinite(x))
      return std::nullopt;
    return x;
  }

  std::optional<unsigned long long>
  parse_count(std::string_view token)
  {
    unsigned long long n = 0;
    if (token.empty() || !std::isdigit((unsigned char)token.front()))
      return std::nullopt;
    const auto res =
      std::from_chars(token.data(), token.data() + token.size(), n, 10);
    if (res.ec != std::errc() || res.ptr != token.data() + token.size())
      return std::nullopt;
    return n;
  }
} // namespace rockfill::dem
