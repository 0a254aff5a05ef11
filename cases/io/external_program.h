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

  /// Where spawn_program() connects the child's streams, and where it runs.
  struct SpawnOptions
  {
    /// The child's working folder; empty: the caller's.
    std::string working_directory;
    /// stdout and stderr to this file (created or truncated); empty:
    /// stdout to /dev/null and stderr to `stderr_fd`.
    std::string output_file;
    /// With no output_file: the descriptor that becomes stderr (-1: the
    /// caller's stderr).
    int stderr_fd = -1;
    /// A process group of its own: a Ctrl-C at the terminal does not reach
    /// the child.
    bool own_process_group = false;
    /// The child's environment without an MPI launcher's variables
    /// (OMPI_*, OPAL_*, PMIX_*, PMI_*, HYDRA_*): a process a study rank
    /// starts is a program of its own, not a rank of the study's job.
    bool without_mpi_environment = false;
  };

  /**
   * @brief Starts `argv[0]` (a path) with the argument vector `argv`,
   * stdin on /dev/null, as `options` says, and returns its pid without
   * waiting. No shell parses anything. Throws std::runtime_error
   * ("cannot start …: reason") if the program does not start.
   */
  int
  spawn_program(const std::vector<std::string> &argv,
                const SpawnOptions             &options);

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
