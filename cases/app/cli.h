// The `rockfill` command line: run, resume, print-parameters, weibull,
// study, --help, --version.
#pragma once

#include <cases/run/run_hooks.h>

namespace rockfill::cases
{
  /**
   * @brief Entry point of the rockfill executable. `hooks` are injected
   * into a run (the tests' stop points; none in production).
   * Exit status: 0 success, 1 a run that failed (summary.json says why),
   * 2 bad input (one line per problem on stderr, nothing written), 128 +
   * the signal number when SIGINT or SIGTERM stopped a run.
   */
  int
  cli_main(int argc, char **argv, const RunHooks &hooks = {});
} // namespace rockfill::cases
