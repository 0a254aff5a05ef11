// The tests' rockfill with a stop point: `rockfill_stop_trigger TRIGGER
// ARGS...` runs `rockfill ARGS...` with SIGTERM raised at TRIGGER, injected
// through cases::RunHooks (production code reads no test hook):
//   poll:N       at the N-th poll of the time loops,
//   held:N       at the first poll from the N-th on with the platens held,
//   output:NAME  when output file NAME is complete, before its rename.
// The signal then takes the ordinary way through the run's handler.
#include <cases/app/cli.h>

#include <csignal>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

int
main(int argc, char **argv)
{
  if (argc < 3)
    {
      std::cerr << "usage: rockfill_stop_trigger poll:N|held:N|output:NAME "
                   "ARGS...\n";
      return 2;
    }
  const std::string         trigger = argv[1];
  rockfill::cases::RunHooks hooks;
  const auto                value = trigger.substr(trigger.find(':') + 1);
  if (trigger.rfind("poll:", 0) == 0)
    {
      const unsigned long at = std::strtoul(value.c_str(), nullptr, 10);
      hooks.after_poll       = [at](const unsigned long n, bool) {
        if (n == at)
          std::raise(SIGTERM);
      };
    }
  else if (trigger.rfind("held:", 0) == 0)
    {
      const unsigned long at   = std::strtoul(value.c_str(), nullptr, 10);
      auto                done = std::make_shared<bool>(false);
      hooks.after_poll = [at, done](const unsigned long n, const bool held) {
        if (!*done && n >= at && held)
          {
            *done = true;
            std::raise(SIGTERM);
          }
      };
    }
  else if (trigger.rfind("output:", 0) == 0)
    {
      auto done           = std::make_shared<bool>(false);
      hooks.before_rename = [value, done](const std::string &name) {
        if (!*done && name == value)
          {
            *done = true;
            std::raise(SIGTERM);
          }
      };
    }
  else
    {
      std::cerr << "rockfill_stop_trigger: unknown trigger '" << trigger
                << "'\n";
      return 2;
    }
  // argv[1] becomes the program name of the rockfill command line
  argv[1] = argv[0];
  return rockfill::cases::cli_main(argc - 1, argv + 1, hooks);
}
