// Reading a saved specimen (the format of Specimen::save): every number
// strict (dem::parse_finite), the contents checked as a whole (a cell of
// positive size, bodies inside it at a sane speed, bonds between existing
// members), every problem of the file reported at once with its line.
#include <cases/scenes/oedometer/specimen.h>

#include <cases/input/input_error.h>
#include <cases/input/parameter_binding.h>

#include <dem/io/text_input.h>

#include <climits>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace rockfill::cases
{
  namespace
  {
    /// The grains of a prepared specimen are nearly at rest: a member at
    /// 1 km/s (a fifth of the wave speed in rock) would cross the cell
    /// within a millisecond, so such a file is damaged, not a specimen.
    constexpr double max_speed = 1e3;

    /// At most this many problems are listed (then how many more).
    constexpr std::size_t max_problems = 20;

    std::string
    text(const double x)
    {
      return default_text(x);
    }

    /// The lines of a specimen file, each problem naming the file and line.
    class SpecimenReader
    {
    public:
      explicit SpecimenReader(const std::string &path)
          : path_(path)
      {
        try
          {
            // a FIFO or device is refused before it is opened (it would
            // block or never end); a UTF-8 byte-order mark is dropped
            lines_.str(dem::read_text_file(path, "specimen file"));
          }
        catch (const dem::InputFileError &e)
          {
            throw InputError(e.what());
          }
      }

      unsigned
      line() const
      {
        return line_no_;
      }

      bool
      ok() const
      {
        return n_problems_ == 0;
      }

      /// A problem of line `line`; reading goes on.
      void
      problem_at(const unsigned line, const std::string &what)
      {
        if (++n_problems_ <= max_problems)
          problems_.push_back("specimen file '" + path_ + "' line " +
                              std::to_string(line) + ": " + what);
      }

      void
      problem(const std::string &what)
      {
        problem_at(line_no_, what);
      }

      /// A problem after which the file cannot be read on: thrown with the
      /// problems found before it.
      [[noreturn]] void
      fail(const std::string &what)
      {
        problem(what);
        throw_problems();
      }

      /// Throws the problems found, if any.
      void
      finish() const
      {
        if (n_problems_ > 0)
          throw_problems();
      }

      /// The words of the next line.
      std::vector<std::string>
      words()
      {
        std::string l;
        if (!std::getline(lines_, l))
          fail("unexpected end of file");
        ++line_no_;
        std::istringstream       s(l);
        std::vector<std::string> w;
        for (std::string t; s >> t;)
          w.push_back(t);
        return w;
      }

      /// The next line's n values (`what` names them).
      std::vector<std::string>
      values(const std::size_t n, const std::string &what)
      {
        auto w = words();
        if (w.size() != n)
          fail(what + ": expected " + std::to_string(n) + " values, found " +
               std::to_string(w.size()));
        return w;
      }

      /// A line `key v1 .. vn`: its n values.
      std::vector<std::string>
      keyword(const std::string &key, const std::size_t n)
      {
        auto w = words();
        if (w.empty() || w.front() != key)
          fail("expected '" + key + "', found '" + (w.empty() ? "" : w[0]) +
               "'");
        w.erase(w.begin());
        if (w.size() != n)
          fail("'" + key + "' needs " + std::to_string(n) +
               " value(s), found " + std::to_string(w.size()));
        return w;
      }

      /// A finite decimal number, or NaN and a problem.
      double
      number(const std::string &token, const std::string &name)
      {
        if (const auto x = dem::parse_finite(token))
          return *x;
        problem(name + " '" + token + "' is not a finite decimal number");
        return std::numeric_limits<double>::quiet_NaN();
      }

      /// A whole number, or nothing and a problem.
      std::optional<unsigned>
      index(const std::string &token, const std::string &name)
      {
        if (const auto n = dem::parse_count(token); n && *n <= UINT_MAX)
          return static_cast<unsigned>(*n);
        problem(name + " '" + token + "' is not a whole number");
        return std::nullopt;
      }

      /// A count the lines that follow depend on: a bad one ends reading.
      /// Counts are not trusted for allocation: a truncated or damaged
      /// file ends with "unexpected end of file", not an allocation failure.
      unsigned
      count(const std::string &token, const std::string &name)
      {
        if (const auto n = dem::parse_count(token); n && *n <= UINT_MAX)
          return static_cast<unsigned>(*n);
        fail(name + " '" + token + "' is not a whole number");
      }

      /// The rest of the file holds nothing but blank lines.
      void
      expect_end()
      {
        for (std::string l; std::getline(lines_, l);)
          {
            ++line_no_;
            if (l.find_first_not_of(" \t\r") != std::string::npos)
              return problem("text after 'end'");
          }
      }

    private:
      [[noreturn]] void
      throw_problems() const
      {
        auto lines = problems_;
        if (n_problems_ > max_problems)
          lines.push_back("specimen file '" + path_ +
                          "': " + std::to_string(n_problems_ - max_problems) +
                          " more problem(s) not shown");
        throw InputError(lines);
      }

      std::string              path_;
      std::istringstream       lines_;
      unsigned                 line_no_    = 0;
      std::size_t              n_problems_ = 0;
      std::vector<std::string> problems_;
    };

    /// `x` (finite, else reported already) within [lo, hi].
    void
    check_range(SpecimenReader    &r,
                const double       x,
                const double       lo,
                const double       hi,
                const std::string &name)
    {
      if (std::isfinite(x) && !(x >= lo && x <= hi))
        r.problem(name + " = " + text(x) + " is outside [" + text(lo) + ", " +
                  text(hi) + "]");
    }

    /// The walls as the cell has them: bottom and top horizontal, right and
    /// left vertical, the bottom below the top, the left of the right.
    void
    check_walls(SpecimenReader &r, const Specimen &sp, const unsigned line0)
    {
      const auto  &w        = sp.sim.walls;
      const double tol      = 1e-9 * std::max(sp.width, sp.height);
      const char  *names[4] = {"bottom", "right", "top", "left"};
      for (unsigned k = 0; k < 4; ++k)
        {
          const bool   horizontal = k % 2 == 0;
          const double d =
            horizontal ? w[k].a.y() - w[k].b.y() : w[k].a.x() - w[k].b.x();
          if (std::abs(d) > tol)
            r.problem_at(line0 + k,
                         std::string("the ") + names[k] + " wall is not " +
                           (horizontal ? "horizontal" : "vertical"));
        }
      if (!(w[bottom_wall].a.y() < w[top_wall].a.y()))
        r.problem_at(line0 + top_wall, "the top wall is not above the bottom");
      if (!(w[left_wall].a.x() < w[right_wall].a.x()))
        r.problem_at(line0 + right_wall,
                     "the right wall is not right of the left");
    }

    void
    read_cell(SpecimenReader &r, Specimen &sp)
    {
      if (const auto v = r.keyword("rockfill-specimen", 1); v[0] != "1")
        r.fail("unsupported specimen version '" + v[0] +
               "' (version 1 is read)");
      sp.sim       = dem::Simulation<2>();
      const auto c = r.keyword("cell", 3);
      sp.width     = r.number(c[0], "cell width");
      sp.height    = r.number(c[1], "cell height");
      sp.density   = r.number(c[2], "density");
      // the ranges of specimen/width, specimen/height and specimen/density
      check_range(r, sp.width, 1e-3, 100.0, "cell width (m)");
      check_range(r, sp.height, 1e-3, 100.0, "cell height (m)");
      check_range(r, sp.density, 1.0, 1e5, "density (kg/m^3)");
      if (r.count(r.keyword("walls", 1)[0], "wall count") != 4)
        r.fail("expected 4 walls");
      set_cell_walls(sp.sim, sp.width, sp.height, 1.0, 1.0, 0.0);
      const unsigned wall_line = r.line() + 1;
      for (unsigned k = 0; k < 4; ++k)
        {
          const auto t = r.values(4, "wall line (ax ay bx by)");
          auto      &w = sp.sim.walls[k];
          w.a.x()      = r.number(t[0], "wall ax");
          w.a.y()      = r.number(t[1], "wall ay");
          w.b.x()      = r.number(t[2], "wall bx");
          w.b.y()      = r.number(t[3], "wall by");
        }
      if (r.ok())
        check_walls(r, sp, wall_line);
      const unsigned n = r.count(r.keyword("grains", 1)[0], "grain count");
      sp.exo_radii.clear();
      for (unsigned k = 0; k < n; ++k)
        {
          const double rad =
            r.number(r.values(1, "grain radius")[0], "grain radius");
          // against the cell width only if that is sound (else reported)
          const bool fits = !(sp.width >= 1e-3) || 2.0 * rad <= sp.width;
          if (std::isfinite(rad) && !(rad > 0.0 && fits))
            r.problem("grain radius " + text(rad) +
                      " m: allowed 0 < radius <= cell width / 2");
          sp.exo_radii.push_back(rad);
        }
    }

    /// One body line and its member lines; the body is added to `sp` if
    /// all its values are sound. The number of members it declares.
    unsigned
    read_body(SpecimenReader &r, Specimen &sp, std::vector<unsigned> &lines)
    {
      const auto t =
        r.values(8, "body line (x y angle vx vy spin members grain)");
      const unsigned line = r.line();
      // one declaration per value: problems are listed in the line's order
      const double      bx = r.number(t[0], "body x");
      const double      by = r.number(t[1], "body y");
      const dem::Vec<2> x(bx, by);
      const double      q  = r.number(t[2], "body angle");
      const double      vx = r.number(t[3], "body vx");
      const double      vy = r.number(t[4], "body vy");
      const dem::Vec<2> v(vx, vy);
      const double      w  = r.number(t[5], "body spin");
      const unsigned    nm = r.count(t[6], "member count");
      const auto        g  = r.index(t[7], "body grain");
      bool ok = x.allFinite() && v.allFinite() && std::isfinite(q) &&
                std::isfinite(w) && g.has_value();
      if (nm == 0)
        r.fail("a body needs at least one member");
      if (g && *g >= sp.exo_radii.size())
        {
          r.problem("body's grain " + std::to_string(*g) +
                    " is not one of the " +
                    std::to_string(sp.exo_radii.size()) + " grains");
          ok = false;
        }
      std::vector<dem::Vec<2>> off;
      std::vector<double>      rad;
      for (unsigned m = 0; m < nm; ++m)
        {
          const auto   u  = r.values(3, "member line (x y r)");
          const double ox = r.number(u[0], "member x");
          const double oy = r.number(u[1], "member y");
          dem::Vec<2>  o(ox, oy);
          const double rm = r.number(u[2], "member radius");
          if (std::isfinite(rm) && !(rm > 0.0))
            r.problem("member radius " + text(rm) + " m must be > 0");
          ok = ok && o.allFinite() && rm > 0.0;
          off.push_back(o);
          rad.push_back(rm);
        }
      // a bad density is reported already; the body cannot be built
      if (!ok || !(sp.density >= 1.0 && sp.density <= 1e5))
        return nm;
      sp.sim.particles.add_body_state(x, q, v, w, off, rad, sp.density);
      sp.body_grain.push_back(*g);
      lines.push_back(line);
      return nm;
    }

    /// Every member inside the cell the walls bound (half a radius of
    /// overlap with a wall allowed, as a settled packing has at most), and
    /// no member faster than max_speed.
    void
    check_bodies(SpecimenReader              &r,
                 const Specimen              &sp,
                 const std::vector<unsigned> &lines)
    {
      const auto  &p  = sp.sim.particles;
      const auto  &wl = sp.sim.walls;
      const double x0 = wl[left_wall].a.x(), x1 = wl[right_wall].a.x();
      const double y0 = wl[bottom_wall].a.y(), y1 = wl[top_wall].a.y();
      for (unsigned b = 0; b < p.n_bodies(); ++b)
        for (unsigned m = p.member_begin[b]; m < p.member_begin[b + 1]; ++m)
          {
            const auto  &c = p.mx[m];
            const double s = 0.5 * p.radius[m];
            if (c.x() < x0 + s || c.x() > x1 - s || c.y() < y0 + s ||
                c.y() > y1 - s)
              {
                r.problem_at(lines[b],
                             "body " + std::to_string(b) + ": member at (" +
                               text(c.x()) + ", " + text(c.y()) +
                               ") with radius " + text(p.radius[m]) +
                               " m is outside the cell [" + text(x0) + ", " +
                               text(x1) + "] x [" + text(y0) + ", " + text(y1) +
                               "] m (half a radius of overlap allowed)");
                break;
              }
            // hypot: 1e300 m/s is said as such, not as an overflow to inf
            const double speed = std::hypot(p.mv[m].x(), p.mv[m].y());
            if (!(speed <= max_speed))
              {
                r.problem_at(lines[b],
                             "body " + std::to_string(b) + " moves at " +
                               text(speed) + " m/s; allowed: at most " +
                               text(max_speed) + " m/s");
                break;
              }
          }
    }

    /// The bodies; the number of members they declare.
    unsigned
    read_bodies(SpecimenReader &r, Specimen &sp)
    {
      const unsigned n = r.count(r.keyword("bodies", 1)[0], "body count");
      sp.body_grain.clear();
      std::vector<unsigned> lines;
      unsigned              n_members = 0;
      for (unsigned b = 0; b < n; ++b)
        n_members += read_body(r, sp, lines);
      sp.sim.particles.update_members();
      if (r.ok())
        check_bodies(r, sp, lines);
      return n_members;
    }

    /// A bond line: members that exist, a positive section and stiffness,
    /// strengths >= 0; the bond is added if all its values are sound.
    void
    read_bond(SpecimenReader  &r,
              Specimen        &sp,
              dem::BondSet<2> &bonds,
              const unsigned   n_members)
    {
      const auto t = r.values(
        12, "bond line (a b radius kn ks tensile shear fn fs m state grain)");
      const auto a = r.index(t[0], "bond member"),
                 b = r.index(t[1], "bond member");
      dem::BondProperties pr;
      const double        radius = r.number(t[2], "bond radius");
      pr.kn                      = r.number(t[3], "bond kn");
      pr.ks                      = r.number(t[4], "bond ks");
      pr.tensile_strength        = r.number(t[5], "bond tensile strength");
      pr.shear_strength          = r.number(t[6], "bond shear strength");
      const double fn            = r.number(t[7], "bond fn"),
                   fs            = r.number(t[8], "bond fs"),
                   m             = r.number(t[9], "bond moment");
      const auto state           = r.index(t[10], "bond state");
      const auto g               = r.index(t[11], "bond grain");
      if (a && b && (*a >= n_members || *b >= n_members || *a == *b))
        r.problem(
          "bond members " + std::to_string(*a) + ", " + std::to_string(*b) +
          " must be two different members of the " + std::to_string(n_members));
      if (std::isfinite(radius) && !(radius > 0.0))
        r.problem("bond radius " + text(radius) + " m must be > 0");
      if (std::isfinite(pr.kn) && !(pr.kn > 0.0))
        r.problem("bond kn " + text(pr.kn) + " must be > 0");
      for (const double x : {pr.ks, pr.tensile_strength, pr.shear_strength})
        if (std::isfinite(x) && x < 0.0)
          r.problem("bond stiffness or strength " + text(x) + " must be >= 0");
      if (g && *g >= sp.exo_radii.size())
        r.problem("bond's grain " + std::to_string(*g) + " is not one of the " +
                  std::to_string(sp.exo_radii.size()) + " grains");
      if (state && *state > 2)
        r.problem("bond state " + std::to_string(*state) + " is not 0, 1 or 2");
      if (!r.ok())
        return; // nothing is built from a file with problems
      const double rmin    = std::min(sp.sim.particles.radius.at(*a),
                                   sp.sim.particles.radius.at(*b));
      pr.radius_multiplier = radius / rmin;
      try
        {
          const unsigned i = bonds.add(sp.sim.particles, *a, *b, pr, *g);
          bonds.restore(i, {fn, fs, m}, static_cast<dem::BondState>(*state));
        }
      catch (const std::exception &e)
        {
          r.problem(std::string("bad bond: ") + e.what());
        }
    }
  } // namespace

  void
  Specimen::load(const std::string &path, Specimen &sp)
  {
    SpecimenReader r(path);
    read_cell(r, sp);
    const unsigned n_members = read_bodies(r, sp);
    const unsigned n         = r.count(r.keyword("bonds", 1)[0], "bond count");
    if (n > 0)
      {
        auto &bonds = sp.sim.enable_bonds();
        for (unsigned k = 0; k < n; ++k)
          read_bond(r, sp, bonds, n_members);
      }
    const unsigned broken =
      r.count(r.keyword("broken_in_preparation", 1)[0], "broken bond count");
    if (broken > n)
      r.problem("broken_in_preparation " + std::to_string(broken) +
                " is more than the " + std::to_string(n) + " bonds");
    sp.bonds_broken_in_preparation = broken;
    r.keyword("end", 0);
    r.expect_end();
    r.finish();
  }
} // namespace rockfill::cases
