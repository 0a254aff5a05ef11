// Coupler: sub-cycled, staggered exchange between the DEM and FE walls with
// relaxation and the per-exchange checks.
#include <coupling/coupler.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace rockfill::coupling
{
  namespace
  {
    using Clock = std::chrono::steady_clock;

    double
    seconds_since(const Clock::time_point t0)
    {
      return std::chrono::duration<double>(Clock::now() - t0).count();
    }

    const CouplingParameters &
    validated(const CouplingParameters &p)
    {
      p.validate();
      return p;
    }

    /// The Aitken state of the parameters (a dummy one when not used).
    AitkenRelaxation
    make_aitken(const CouplingParameters &p)
    {
      if (p.relaxation == CouplingParameters::Relaxation::aitken)
        return AitkenRelaxation(p.relaxation_factor,
                                p.min_relaxation_factor,
                                p.max_relaxation_factor);
      return AitkenRelaxation(1, 1, 1);
    }

    std::string
    number(const double x, const int precision = 6)
    {
      std::ostringstream s;
      s.precision(precision);
      s << x;
      return s.str();
    }

    std::string
    vec_string(const dem::Vec<2> &v)
    {
      return "(" + number(v.x(), 17) + ", " + number(v.y(), 17) + ") N";
    }

    const char *const remedy =
      "use a smaller 'exchange interval', 'relaxation = constant' with a "
      "smaller 'relaxation factor', or 'relaxation = aitken'";
  } // namespace

  Coupler::Coupler(dem::Simulation<2>       &sim,
                   const CouplingParameters &parameters)
      : sim(sim)
      , parameters_(validated(parameters))
      , aitken(make_aitken(parameters))
      , self(std::make_shared<Coupler *>(this))
  {
    stats.exchange_interval = parameters_.exchange_interval;
    stats.relaxation =
      CouplingParameters::relaxation_name(parameters_.relaxation);
    const double omega0 =
      parameters_.relaxation == CouplingParameters::Relaxation::none ?
        1.0 :
        parameters_.relaxation_factor;
    stats.last_relaxation_factor = omega0;
    stats.min_relaxation_factor  = omega0;
    stats.max_relaxation_factor  = omega0;
    // The hook holds a copy of `self`: after ~Coupler it finds null.
    std::shared_ptr<Coupler *> slot = self;
    // a wall hook: the coupler reads the facets' loads and moves the
    // facets, never the members, so the DEM step keeps its fused body pass
    sim.wall_hooks.push_back([slot](dem::Simulation<2> &s) {
      if (*slot != nullptr)
        (*slot)->on_walls_loaded(s);
    });
  }

  Coupler::~Coupler()
  {
    *self = nullptr;
  }

  FeWall &
  Coupler::add_wall(fem::ElasticBody<2> &body, const dem::LinearContact &law)
  {
    for (const auto &w : walls)
      if (&w->body() == &body)
        throw CouplingError("coupling: FE body '" + w->name() +
                            "' is coupled twice");
    walls.push_back(std::make_unique<FeWall>(body, law));
    walls.back()->attach(sim);
    oscillation.emplace_back(parameters_.oscillation_window);
    // the interface vector changed length: restart the relaxation history
    aitken.reset();
    return *walls.back();
  }

  FeWall &
  Coupler::reattach_wall(fem::ElasticBody<2>      &body,
                         const dem::LinearContact &law,
                         const unsigned int        first_wall)
  {
    for (const auto &w : walls)
      if (&w->body() == &body)
        throw CouplingError("coupling: FE body '" + w->name() +
                            "' is coupled twice");
    walls.push_back(std::make_unique<FeWall>(body, law));
    walls.back()->reattach(sim, first_wall);
    oscillation.emplace_back(parameters_.oscillation_window);
    aitken.reset();
    return *walls.back();
  }

  std::string
  Coupler::description() const
  {
    std::ostringstream s;
    s << walls.size() << " FE bod" << (walls.size() == 1 ? "y" : "ies")
      << " coupled, exchange every " << parameters_.exchange_interval
      << " DEM step" << (parameters_.exchange_interval == 1 ? "" : "s")
      << ", staggered (facets lag the loads by one interval), relaxation "
      << stats.relaxation;
    switch (parameters_.relaxation)
      {
        case CouplingParameters::Relaxation::none:
          s << " (omega = 1)";
          break;
        case CouplingParameters::Relaxation::constant:
          s << " (omega = " << parameters_.relaxation_factor << ")";
          break;
        case CouplingParameters::Relaxation::aitken:
          s << " (omega_0 = " << parameters_.relaxation_factor << ", bounds ["
            << parameters_.min_relaxation_factor << ", "
            << parameters_.max_relaxation_factor
            << "], last omega = " << stats.last_relaxation_factor << ")";
          break;
      }
    return s.str();
  }

  void
  Coupler::on_walls_loaded(dem::Simulation<2> &s)
  {
    const double dt = s.time_step();
    for (auto &w : walls)
      w->record_step(s);
    ++steps_in_interval;
    interval_time += dt;
    ++stats.n_steps;
    if (steps_in_interval >= parameters_.exchange_interval && !walls.empty())
      exchange(s);
    for (auto &w : walls)
      w->advance(s, dt);
  }

  void
  Coupler::exchange(dem::Simulation<2> &s)
  {
    const auto   t0        = Clock::now();
    const auto   k         = stats.n_exchanges + 1; // this exchange
    const double tolerance = 1e-12;

    // 1. mean loads of the interval -> consistent FE loads; F_DEM == F_FE
    double mismatch = 0;
    for (auto &w : walls)
      {
        const FeWall::LoadTotals t    = w->apply_mean_loads();
        const double             diff = (t.dem_force - t.fe_force).norm();
        const double             rel =
          t.load_scale > 0 ? diff / t.load_scale : (diff > 0 ? 1.0 : 0.0);
        mismatch = std::max(mismatch, rel);
        if (!(rel <= tolerance))
          throw CouplingError(
            "coupling: at exchange " + std::to_string(k) +
            " the FE load on "
            "body '" +
            w->name() + "' totals " + vec_string(t.fe_force) +
            " but the DEM force on its facets totals " +
            vec_string(t.dem_force) + " (relative difference " + number(rel) +
            " > 1e-12): a contact load was lost on the way "
            "(walls changed behind the coupler, or a load point outside the "
            "contact face); couple the body before its walls are touched and "
            "do not modify the coupled segments");
      }

    // 2. solve every body
    double solve_time = 0;
    for (auto &w : walls)
      {
        w->solve();
        solve_time += w->body().statistics().last_solve_time_s;
      }

    // 3. residual of the interface vector and the relaxation factor
    std::vector<double> r;
    double              residual = 0, r2 = 0, u2 = 0;
    for (const auto &w : walls)
      {
        const auto &u_fe = w->fe_displacement();
        const auto &u    = w->displacement();
        for (std::size_t i = 0; i < u.size(); ++i)
          {
            r.push_back(u_fe[i] - u[i]);
            r2 += r.back() * r.back();
            u2 += u_fe[i] * u_fe[i];
          }
        for (std::size_t i = 0; i + 1 < u.size(); i += 2)
          residual =
            std::max(residual,
                     std::hypot(u_fe[i] - u[i], u_fe[i + 1] - u[i + 1]));
      }
    double omega = 1.0;
    switch (parameters_.relaxation)
      {
        case CouplingParameters::Relaxation::none:
          omega = 1.0;
          break;
        case CouplingParameters::Relaxation::constant:
          omega = parameters_.relaxation_factor;
          break;
        case CouplingParameters::Relaxation::aitken:
          omega = aitken.next(r);
          break;
      }

    // 4. the step U_{k+1} - U_k = omega r_k, and the stability checks
    double r_min = std::numeric_limits<double>::infinity();
    for (const double radius : s.particles.radius)
      r_min = std::min(r_min, radius);
    std::vector<double> step(r.size());
    for (std::size_t i = 0; i < r.size(); ++i)
      step[i] = omega * r[i];
    double      max_step = 0;
    std::string worst;
    {
      std::size_t offset = 0;
      for (const auto &w : walls)
        {
          const std::size_t n = w->displacement().size();
          for (std::size_t i = offset; i + 1 < offset + n; i += 2)
            {
              const double d = std::hypot(step[i], step[i + 1]);
              if (d > max_step)
                {
                  max_step = d;
                  worst    = w->name();
                }
            }
          offset += n;
        }
    }
    if (std::isfinite(r_min) && max_step > parameters_.max_facet_step * r_min)
      throw CouplingError(
        "coupling: unstable exchange: at exchange " + std::to_string(k) +
        " (t = " + number(s.time()) + " s) a facet node of body '" + worst +
        "' would move by " + number(max_step) +
        " m, more than 'maximum "
        "facet step' = " +
        number(parameters_.max_facet_step) + " x the smallest member radius " +
        number(r_min) +
        " m: the wall is too soft for the exchange interval (the staggered "
        "scheme amplifies the wall displacement); " +
        remedy);
    if (std::isfinite(r_min))
      {
        std::size_t offset = 0;
        for (unsigned int b = 0; b < walls.size(); ++b)
          {
            const auto         &u = walls[b]->displacement();
            std::vector<double> d(step.begin() + offset,
                                  step.begin() + offset + u.size());
            double              u_old = 0, u_new = 0;
            for (std::size_t i = 0; i < u.size(); ++i)
              {
                u_old += u[i] * u[i];
                u_new += (u[i] + d[i]) * (u[i] + d[i]);
              }
            offset += u.size();
            const auto verdict =
              oscillation[b].add(d,
                                 1e-5 * r_min,
                                 std::sqrt(std::max(u_old, u_new)));
            if (verdict == OscillationDetector::Verdict::none)
              continue;
            const std::string what =
              verdict == OscillationDetector::Verdict::growing ?
                "growing oscillation of the wall displacement: the facet "
                "displacement increments of body '" +
                  walls[b]->name() + "' reversed and grew over the last " +
                  std::to_string(oscillation[b].run_length()) +
                  " exchanges (by a factor " +
                  number(oscillation[b].run_growth()) + ")" :
                "sustained oscillation of the wall displacement: the facets "
                "of body '" +
                  walls[b]->name() +
                  "' jumped back and forth by more than half their "
                  "displacement at each of the last " +
                  std::to_string(oscillation[b].sustained_length()) +
                  " exchanges (members losing and regaining contact)";
            throw CouplingError(
              "coupling: unstable exchange: " + what + " at exchange " +
              std::to_string(k) + " (t = " + number(s.time()) +
              " s): the wall is too soft for the exchange interval; " + remedy);
          }
      }

    // 5. move the facets (they take effect at the next advance())
    {
      std::size_t offset = 0;
      for (auto &w : walls)
        {
          std::vector<double> u = w->displacement();
          for (std::size_t i = 0; i < u.size(); ++i)
            u[i] += step[offset + i];
          w->set_displacement(u, interval_time);
          offset += u.size();
        }
    }

    // 6. statistics
    stats.n_exchanges            = k;
    stats.last_relaxation_factor = omega;
    stats.min_relaxation_factor  = std::min(stats.min_relaxation_factor, omega);
    stats.max_relaxation_factor  = std::max(stats.max_relaxation_factor, omega);
    stats.last_force_mismatch    = mismatch;
    stats.max_force_mismatch     = std::max(stats.max_force_mismatch, mismatch);
    stats.last_residual_m        = residual;
    stats.last_relative_residual =
      u2 > 0 ? std::sqrt(r2 / u2) : (r2 > 0 ? 1.0 : 0.0);
    stats.last_step_m          = max_step;
    stats.max_step_m           = std::max(stats.max_step_m, max_step);
    stats.last_wall_contacts   = 0;
    stats.last_vertex_contacts = 0;
    for (const auto &w : walls)
      {
        stats.last_wall_contacts += w->mean_contacts();
        stats.last_vertex_contacts += w->mean_vertex_contacts();
      }
    stats.last_fe_solve_time_s = solve_time;
    stats.total_fe_solve_time_s += solve_time;
    stats.last_exchange_time_s = seconds_since(t0);
    stats.total_exchange_time_s += stats.last_exchange_time_s;
    steps_in_interval = 0;
    interval_time     = 0;

    for (auto &h : exchange_hooks)
      h(*this);
  }

  Coupler::SupportBalance
  Coupler::support_balance()
  {
    SupportBalance b;
    b.exchange = stats.n_exchanges;
    for (const auto &w : walls)
      {
        dem::Vec<2> R_body = dem::Vec<2>::Zero();
        for (const auto &[id, R] : w->support_reactions())
          R_body += dem::Vec<2>(R[0], R[1]);
        const auto        F = w->body().total_applied_load();
        const dem::Vec<2> F_body(F[0], F[1]);
        b.reactions += R_body;
        b.applied += F_body;
        // equilibrium of the body: R + F = 0
        const double scale = F_body.norm();
        const double gap   = (R_body + F_body).norm();
        b.relative_imbalance =
          std::max(b.relative_imbalance, scale > 0 ? gap / scale : gap);
      }
    last_balance = b;
    return b;
  }
} // namespace rockfill::coupling
