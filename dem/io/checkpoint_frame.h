// The frame of a checkpoint: a text line that says what the file is, its
// layout version, the length of the content and its CRC-32, then the
// content. Checked before a single byte of the content is decoded, so that
// a truncated, extended, damaged or foreign file is refused instead of
// being restored into an impossible model.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rockfill::dem
{
  /// A checkpoint that cannot be restored: the message says why.
  class CheckpointError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /// The CRC-32 (IEEE 802.3, as zlib's crc32()) of `bytes`.
  std::uint32_t
  crc32(std::string_view bytes);

  /**
   * @brief Writes "MAGIC VERSION length=N crc32=XXXXXXXX\n" and then
   * `content` to `out`.
   */
  void
  write_framed(std::ostream      &out,
               const std::string &magic,
               unsigned           version,
               std::string_view   content);

  /**
   * @brief The content of `framed` (the whole file or stream) after checking
   * its frame: the magic, the version, the length (the content must be
   * exactly that long) and the CRC-32. Throws CheckpointError with the
   * reason, worded to follow the file's name ("is not a rockfill WHAT",
   * "has layout version ...", "is damaged: ..."); `what` names the kind of
   * file ("run checkpoint", "DEM checkpoint").
   */
  std::string_view
  read_framed(std::string_view   framed,
              const std::string &magic,
              unsigned           version,
              const std::string &what);
} // namespace rockfill::dem
