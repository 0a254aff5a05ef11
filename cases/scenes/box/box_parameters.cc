// The parameters of the `box` scene: declared per subsection, checked.
#include <cases/scenes/box/box_parameters.h>

#include <cases/input/input_error.h>
#include <cases/input/parameter_binding.h>

#include <cmath>
#include <string>

namespace rockfill::cases
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  BoxParameters::declare(ParameterHandler &prm)
  {
    contact.declare(prm);
    integration.declare(prm);
    box.declare(prm);
    wall.declare(prm, "walls", "member-wall contacts");
    grains.declare(prm);
    packing.declare(prm);
    settle.declare(prm);
    compression.declare(prm);
    recording.declare(prm);
  }

  void
  BoxParameters::Box::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("box");
    bind_parameter(prm,
                   "width",
                   width,
                   "Inner width of the box (m); walls at x = 0 and x = width",
                   Patterns::Double(1e-4, 1e3));
    bind_parameter(prm,
                   "height",
                   height,
                   "Inner height of the box (m); floor at y = 0. 0 = the "
                   "packing file's 'top_wall' header value",
                   Patterns::Double(0.0, 1e3));
    prm.leave_subsection();
  }

  void
  BoxParameters::Packing::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("packing");
    bind_parameter(prm,
                   "source",
                   source,
                   "random: disks placed at random without overlap; file: "
                   "read from 'file' (one 'x y r' per line, m)",
                   Patterns::Selection("random|file"));
    bind_parameter(prm,
                   "file",
                   file,
                   "Packing file (source = file), relative to the scene "
                   "file's folder",
                   Patterns::Anything());
    bind_parameter(prm,
                   "number of disks",
                   n_disks,
                   "Number of disks (source = random)",
                   Patterns::Integer(1, 10000000));
    bind_parameter(prm,
                   "minimum radius",
                   r_min,
                   "Smallest disk radius (m); radii uniform in [min, max]",
                   Patterns::Double(1e-6, 10.0));
    bind_parameter(prm,
                   "maximum radius",
                   r_max,
                   "Largest disk radius (m)",
                   Patterns::Double(1e-6, 10.0));
    bind_parameter(prm,
                   "density",
                   density,
                   "Density of the disks (kg/m^3); mass rho pi r^2 t, t = 1 m",
                   Patterns::Double(1.0, 1e5));
    bind_parameter(prm,
                   "fill height",
                   fill_height,
                   "Height of the region the random disks are placed in "
                   "(m); 0 = the box height",
                   Patterns::Double(0.0, 1e3));
    prm.leave_subsection();
  }

  void
  BoxParameters::Settle::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("settle");
    bind_parameter(prm,
                   "max duration",
                   max_duration,
                   "Longest settling time (simulated s); 0 = no limit",
                   Patterns::Double(0.0, 1e6));
    bind_parameter(prm,
                   "max steps",
                   max_steps,
                   "Most settling steps; 0 = no limit",
                   Patterns::Integer(0));
    bind_parameter(prm,
                   "unbalanced ratio tolerance",
                   unbalanced_ratio,
                   "Settling ends when the mean unbalanced force over the "
                   "mean contact force is below this; 0 = run to the limit",
                   Patterns::Double(0.0, 1.0));
    bind_parameter(prm,
                   "lower top wall",
                   lower_top_wall,
                   "Before compression, move the top wall down onto the "
                   "packing's surface",
                   Patterns::Bool());
    prm.leave_subsection();
  }

  void
  BoxParameters::Compression::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("compression");
    bind_parameter(prm,
                   "mode",
                   mode,
                   "servo: the top wall is servo-controlled to the target "
                   "stress; velocity: it moves down at 'velocity'",
                   Patterns::Selection("servo|velocity"));
    bind_parameter(prm,
                   "target stress",
                   target_stress,
                   "Servo target of the top-wall stress (Pa)",
                   Patterns::Double(0.0, 1e10));
    bind_parameter(prm,
                   "stress tolerance",
                   stress_tolerance,
                   "Servo stage ends when |stress/target - 1| is below "
                   "this and the unbalanced ratio below its tolerance",
                   Patterns::Double(1e-6, 1.0));
    bind_parameter(prm,
                   "unbalanced ratio tolerance",
                   unbalanced_ratio,
                   "Equilibrium tolerance of the servo stage",
                   Patterns::Double(0.0, 1.0));
    bind_parameter(prm,
                   "gain factor",
                   gain,
                   "Servo gain alpha: v = alpha (F_target - F)/(K dt)",
                   Patterns::Double(1e-6, 1.0));
    bind_parameter(prm,
                   "max speed",
                   max_speed,
                   "Servo speed cap (m/s)",
                   Patterns::Double(1e-9, 100.0));
    bind_parameter(prm,
                   "velocity",
                   velocity,
                   "Downward speed of the top wall (m/s, velocity mode)",
                   Patterns::Double(0.0, 100.0));
    bind_parameter(prm,
                   "max duration",
                   max_duration,
                   "Longest compression time (simulated s); 0 = no limit",
                   Patterns::Double(0.0, 1e6));
    bind_parameter(prm,
                   "max steps",
                   max_steps,
                   "Most compression steps; 0 = no limit",
                   Patterns::Integer(0));
    prm.leave_subsection();
  }

  void
  BoxParameters::Recording::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("recording");
    bind_parameter(prm,
                   "rows per stage",
                   rows_per_stage,
                   "History rows recorded per stage (evenly in time over "
                   "the stage's limit)",
                   Patterns::Integer(1, 1000000));
    prm.leave_subsection();
  }

  void
  BoxParameters::check()
  {
    ErrorList errors;
    errors.collect([&] { grains.check(); });

    // cross-checks
    if (packing.r_min > packing.r_max)
      errors.add("packing/minimum radius = " + std::to_string(packing.r_min) +
                 " is larger than packing/maximum radius = " +
                 std::to_string(packing.r_max));
    if (2.0 * packing.r_max >= box.width)
      errors.add("packing/maximum radius = " + std::to_string(packing.r_max) +
                 " m: a disk of that radius is not narrower than box/width = " +
                 std::to_string(box.width) + " m; allowed: 2 r_max < width");
    if (packing.source == "random" && box.height > 0.0)
      {
        // the disks' area, each at least pi r_min^2 t, against the region
        // they are placed in: a random (non-overlapping) placement in 2D
        // cannot exceed the densest random packing of disks, about 0.82
        // (Berryman 1983); above it no placement can succeed
        const double fill =
          packing.fill_height > 0 ? packing.fill_height : box.height;
        const double solids =
          packing.n_disks * M_PI * packing.r_min * packing.r_min;
        const double region = box.width * fill;
        if (solids > 0.82 * region)
          errors.add(
            "packing/number of disks = " + std::to_string(packing.n_disks) +
            ": even at packing/minimum radius they cover " +
            std::to_string(solids / region) +
            " of the box/width x fill height region; allowed: at most "
            "0.82 (random close packing of disks)");
      }
    if (packing.source == "file" && packing.file.empty())
      errors.add("packing/file is empty but packing/source = file");
    if (packing.source == "random" && box.height == 0.0)
      errors.add("box/height = 0 (take it from the packing file) needs "
                 "packing/source = file");
    if (packing.fill_height > box.height && box.height > 0.0)
      errors.add(
        "packing/fill height = " + std::to_string(packing.fill_height) +
        " m is above box/height = " + std::to_string(box.height) + " m");
    if (settle.max_duration == 0.0 && settle.max_steps == 0)
      errors.add("settle: max duration and max steps are both 0 (no limit); "
                 "set one of them");
    if (compression.max_duration == 0.0 && compression.max_steps == 0)
      errors.add("compression: max duration and max steps are both 0 (no "
                 "limit); set one of them");
    if (compression.servo() && compression.target_stress <= 0.0)
      errors.add("compression/target stress must be > 0 in servo mode");
    errors.throw_if_any();
  }
} // namespace rockfill::cases
