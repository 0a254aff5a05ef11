// Reading input files safely: only regular files, a size limit, a UTF-8
// byte-order mark dropped, and numbers parsed strictly (the whole token, a
// finite decimal number). Every reader of a user's file goes through here so
// that a FIFO, a device or a directory is refused at once, never waited on.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rockfill::dem
{
  /// A file that cannot be read as an input file; the message names it.
  class InputFileError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /// The largest input file read (scene, specimen, packing, CSV files and
  /// checkpoints): far above any real input, small enough that a wrong file
  /// is refused before it is read.
  inline constexpr std::uintmax_t max_input_file_bytes = std::uintmax_t(1)
                                                         << 31;

  /**
   * @brief Throws InputFileError, naming `what` and the path, unless `path`
   * is an existing regular file (after symbolic links) of at most
   * `max_bytes`. A FIFO, socket, device or directory is refused before it is
   * opened, so that reading never blocks.
   */
  void
  require_regular_file(const std::string &path,
                       const std::string &what,
                       std::uintmax_t     max_bytes = max_input_file_bytes);

  /**
   * @brief The whole content of a regular file (require_regular_file()
   * first), read in binary mode, without a leading UTF-8 byte-order mark.
   */
  std::string
  read_text_file(const std::string &path,
                 const std::string &what,
                 std::uintmax_t     max_bytes = max_input_file_bytes);

  /// `text` without a leading UTF-8 byte-order mark (EF BB BF).
  std::string_view
  without_bom(std::string_view text);

  /**
   * @brief The number `token` spells, if it is one finite decimal number and
   * nothing else: "1e5", "-0.25", "+3" and ".5" are numbers; "1e5x", "0x1p3"
   * (hex), "inf", "nan", "1e999" (overflows), "" and " 1" are not.
   */
  std::optional<double>
  parse_finite(std::string_view token);

  /// An unsigned integer spelled in decimal digits only (no sign, no
  /// exponent, no hex), if it fits.
  std::optional<unsigned long long>
  parse_count(std::string_view token);
} // namespace rockfill::dem
