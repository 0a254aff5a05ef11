// Progress line.
#include <cases/io/progress.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace rockfill::cases
{
  namespace
  {
    std::string
    clock_text(const double seconds)
    {
      if (!std::isfinite(seconds) || seconds < 0)
        return "?";
      const long s = static_cast<long>(seconds + 0.5);
      char       buf[32];
      if (s >= 3600)
        std::snprintf(
          buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
      else
        std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
      return buf;
    }
  } // namespace

  Progress::Progress(std::string         stage,
                     const double        end_time,
                     const unsigned long max_steps,
                     const bool          may_end_early,
                     const bool          enabled)
      : stage_(std::move(stage))
      , end_time_(end_time)
      , max_steps_(max_steps)
      , may_end_early_(may_end_early)
      , enabled_(enabled)
      , tty_(isatty(STDERR_FILENO) != 0)
      , start_(Clock::now())
      , last_print_(start_)
  {
    // in a log (not a terminal) a line every log_interval_ (10 s)
  }

  void
  Progress::update(const double                        sim_time,
                   const unsigned long                 steps,
                   const std::function<std::string()> &status)
  {
    if (start_time_ < 0)
      {
        start_time_  = sim_time;
        start_steps_ = steps; // a resumed stage starts with its earlier steps
      }
    if (!enabled_ || (++calls_ & 63u) != 0)
      return;
    const auto   now = Clock::now();
    const double since =
      std::chrono::duration<double>(now - last_print_).count();
    if (since < (tty_ ? 1.0 : log_interval_))
      return;
    last_print_ = now;
    print(sim_time, steps, false, "", status ? status() : std::string());
  }

  void
  Progress::finish(const double        sim_time,
                   const unsigned long steps,
                   const std::string  &outcome)
  {
    if (enabled_)
      print(sim_time, steps, true, outcome);
  }

  void
  Progress::print(const double        sim_time,
                  const unsigned long steps,
                  const bool          final_line,
                  const std::string  &outcome,
                  const std::string  &status)
  {
    const double wall =
      std::chrono::duration<double>(Clock::now() - start_).count();
    // steps of this process: a resumed stage counts its earlier steps in
    // `steps`, but not the wall time they took
    const double rate =
      wall > 0 ? (steps - std::min(steps, start_steps_)) / wall : 0.0;
    // fraction done: by simulated time or by steps, whichever is further
    double done = 0.0;
    if (end_time_ > 0 && start_time_ >= 0)
      done = (sim_time - start_time_) / (end_time_ - start_time_);
    if (max_steps_ > 0)
      done = std::max(done, static_cast<double>(steps) / max_steps_);
    const double eta = done > 0 ? wall * (1.0 - done) / done :
                                  std::numeric_limits<double>::infinity();
    char         line[512];
    if (final_line)
      std::snprintf(line,
                    sizeof line,
                    "[%s] t = %.6g s, %lu steps, %.3g steps/s, %s wall: %s",
                    stage_.c_str(),
                    sim_time,
                    steps,
                    rate,
                    clock_text(wall).c_str(),
                    outcome.c_str());
    else
      std::snprintf(line,
                    sizeof line,
                    "[%s] t = %.6g s, %lu steps, %.3g steps/s, ETA %s%s%s%s",
                    stage_.c_str(),
                    sim_time,
                    steps,
                    rate,
                    may_end_early_ ? "at most " : "",
                    clock_text(eta).c_str(),
                    status.empty() ? "" : "; ",
                    status.c_str());
    if (tty_)
      std::fprintf(stderr, "\r%-100s%s", line, final_line ? "\n" : "");
    else
      std::fprintf(stderr, "%s\n", line);
    std::fflush(stderr);
  }
} // namespace rockfill::cases
