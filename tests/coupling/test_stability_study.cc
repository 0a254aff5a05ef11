// The stable region of the exchange interval against the wall modulus on
// the soft-wall box (a study, not a test: hidden, run by hand with
//   coupling_tests "[.study]"
// and it prints a Markdown table).
#include "soft_box.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <iostream>

using namespace rockfill;
using namespace rockfill::coupling;
using namespace rockfill::coupling::test;

TEST_CASE("study: stable region of exchange interval against E", "[.study]")
{
  using R = CouplingParameters::Relaxation;
  std::cout << "| E (Pa) | interval (steps) | relaxation | outcome | steps "
               "| run time (s) | stress (Pa) | rel. residual | last omega "
               "| base deflection (m) |\n|---|---|---|---|---|---|---|---|---"
               "|---|\n";
  for (const double E : {1e7, 1e8, 1e9, 1e10, 2e11})
    for (const unsigned int n : {1u, 10u, 100u, 1000u})
      for (const R relaxation : {R::none, R::constant, R::aitken})
        {
          const auto  out = run_soft_box(E, n, relaxation, 150000);
          std::string outcome =
            !out.stable ?
              (out.error.find("growing") != std::string::npos ?
                 "stopped: growing oscillation" :
               out.error.find("sustained") != std::string::npos ?
                 "stopped: sustained oscillation" :
               out.error.find("facet step") != std::string::npos ?
                 "stopped: facet step" :
                 "stopped: " + out.error.substr(0, 60)) :
              (out.settled ? "stable, settled" : "stable, not settled");
          char line[512];
          std::snprintf(line,
                        sizeof(line),
                        "| %.0e | %u | %s | %s | %lu | %.1f | %.0f | %.1e | "
                        "%.2f | %.2e |\n",
                        E,
                        n,
                        CouplingParameters::relaxation_name(relaxation).c_str(),
                        outcome.c_str(),
                        out.n_steps,
                        out.wall_seconds,
                        out.stress_Pa,
                        out.relative_residual,
                        out.last_omega,
                        out.base_deflection_m);
          std::cout << line << std::flush;
        }
}
