// The frame of a checkpoint: magic, version, length and CRC-32.
#include <dem/io/checkpoint_frame.h>

#include <dem/io/text_input.h>

#include <boost/crc.hpp>

#include <cstdio>
#include <optional>
#include <ostream>
#include <vector>

namespace rockfill::dem
{
  namespace
  {
    std::string
    hex(const std::uint32_t x)
    {
      char s[9];
      std::snprintf(s, sizeof s, "%08x", static_cast<unsigned>(x));
      return s;
    }

    /// `line` fit for a message: at most 80 characters, a byte that is not
    /// printable ASCII shown as '?' (a damaged header may hold any byte).
    std::string
    printable(const std::string_view line)
    {
      std::string s(line.substr(0, 80));
      for (char &c : s)
        if (c < 0x20 || c > 0x7e)
          c = '?';
      return line.size() > 80 ? s + "..." : s;
    }

    /// The words of the header line.
    std::vector<std::string_view>
    words(std::string_view line)
    {
      std::vector<std::string_view> w;
      while (!line.empty())
        {
          const std::size_t sp = line.find(' ');
          w.push_back(line.substr(0, sp));
          if (sp == std::string_view::npos)
            break;
          line.remove_prefix(sp + 1);
        }
      return w;
    }

    /// The number after `key=` in `word`, if it is one.
    std::optional<unsigned long long>
    field(const std::string_view word, const std::string_view key, int base)
    {
      if (word.substr(0, key.size()) != key)
        return std::nullopt;
      const std::string_view v = word.substr(key.size());
      if (base == 10)
        return parse_count(v);
      if (v.size() != 8 ||
          v.find_first_not_of("0123456789abcdef") != std::string_view::npos)
        return std::nullopt;
      return std::stoull(std::string(v), nullptr, 16);
    }
  } // namespace

  std::uint32_t
  crc32(const std::string_view bytes)
  {
    boost::crc_32_type crc;
    crc.process_bytes(bytes.data(), bytes.size());
    return crc.checksum();
  }

  void
  write_framed(std::ostream          &out,
               const std::string     &magic,
               const unsigned         version,
               const std::string_view content)
  {
    out << magic << ' ' << version << " length=" << content.size()
        << " crc32=" << hex(crc32(content)) << '\n';
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
  }

  std::string_view
  read_framed(const std::string_view framed,
              const std::string     &magic,
              const unsigned         version,
              const std::string     &what)
  {
    if (framed.substr(0, magic.size() + 1) != magic + ' ')
      throw CheckpointError("is not a rockfill " + what);
    // a header is short: a missing newline near the start is damage
    const std::size_t eol = framed.substr(0, 256).find('\n');
    if (eol == std::string_view::npos)
      throw CheckpointError("is damaged: its first line is cut");
    const auto w = words(framed.substr(0, eol));
    const auto v = w.size() > 1 ? parse_count(w[1]) : std::nullopt;
    if (!v || *v != version)
      throw CheckpointError(
        "has layout version '" +
        printable(w.size() > 1 ? w[1] : std::string_view()) +
        "'; this program reads version " + std::to_string(version));
    const auto length =
      w.size() == 4 ? field(w[2], "length=", 10) : std::nullopt;
    const auto crc = w.size() == 4 ? field(w[3], "crc32=", 16) : std::nullopt;
    if (!length || !crc)
      throw CheckpointError("is damaged: its first line '" +
                            printable(framed.substr(0, eol)) +
                            "' has no valid length=N crc32=XXXXXXXX");
    const std::string_view content = framed.substr(eol + 1);
    if (content.size() != *length)
      throw CheckpointError(
        "is damaged: " + std::to_string(content.size()) +
        " bytes of content, its header says " + std::to_string(*length) +
        (content.size() < *length ? " (truncated)" : " (extended)"));
    const std::uint32_t got = crc32(content);
    if (got != *crc)
      throw CheckpointError("is damaged: the CRC-32 of its content is " +
                            hex(got) + ", its header says " +
                            hex(static_cast<std::uint32_t>(*crc)));
    return content;
  }
} // namespace rockfill::dem
