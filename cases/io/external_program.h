// Running an external program (gnuplot) without a shell: no text of an
// input file can become a command.
#pragma once

#include <string>
#include <vector>

namespace rockfill::cases
{
  /// The full path of the executable `name` in the folders of $PATH, or
  /// empty if there is none (the shell's `command -v`, without a shell).
  std::string
  find_in_path(const std::string &name);

  /// The outcome of run_program(): the exit status (-1 if the program did
  /// not start or ended by a signal) and the head of what it wrote on
  /// stderr (for the message of a failure).
  struct ProgramResult
  {
    int         status = -1;
    std::string error_text;
  };

  /**
   * @brief Runs `executable` with the argument vector `args` (argv[1..])
   * in the folder `working_directory`, stdin and stdout on /dev/null,
   * and waits for it. The arguments reach the program as they are: no
   * shell parses them.
   */
  ProgramResult
  run_program(const std::string              &executable,
              const std::vector<std::string> &args,
              const std::string              &working_directory);
} // namespace rockfill::cases
