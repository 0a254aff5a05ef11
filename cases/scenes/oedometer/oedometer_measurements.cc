// The oedometer's measurements: one history row from the cell and the
// specimen (void ratio, strain, K0, breakage, coordination).
#include <cases/scenes/oedometer/oedometer_columns.h>
#include <cases/scenes/oedometer/oedometer_scene.h>

#include <algorithm>
#include <cmath>

namespace rockfill::cases
{
  std::vector<std::string>
  OedometerScene::all_columns() const
  {
    auto c = oedometer_columns::names();
    for (const auto &e : cell_->extra_columns())
      c.push_back(e);
    return c;
  }

  std::vector<double>
  OedometerScene::measure(const unsigned stage, const double target) const
  {
    const auto     &sim  = specimen_.sim;
    const auto     &d    = sim.diagnostics();
    const CellState cell = cell_->state();
    const double    h    = cell.height_m;
    const double    top  = cell.top_stress_Pa;
    const double    lat  = cell.lateral_stress_Pa;
    const auto     *b    = sim.bonds();
    const double    broken =
      b && b->size() > 0 ?
           100.0 * (b->n_broken() - at_.broken_at_start) / b->size() :
           0.0;
    // void ratio e = (A_cell - A_s)/A_s; solids = exo-disk (grain) area, the
    // paper's convention, and member-disk area
    const double        a_cell = cell.width_m * h;
    std::vector<double> row    = {sim.time(),
                                  static_cast<double>(stage),
                                  target,
                                  top,
                                  cell.bottom_stress_Pa,
                                  (at_.h0 - h) / at_.h0,
                                  (a_cell - at_.exo_area) / at_.exo_area,
                                  (a_cell - at_.member_area) / at_.member_area,
                                  lat,
                               top > 0 ? lat / top : 0.0,
                                  broken,
                               fragments_ ? static_cast<double>(
                                              fragments_->n_fragments()) :
                                               std::nan(""),
                                  grain_coordination(),
                                  d.unbalanced_ratio,
                                  d.kinetic_energy};
    cell_->measure_extra(at_.h0, row);
    return row;
  }

  double
  OedometerScene::grain_coordination() const
  {
    const auto   &sim = specimen_.sim;
    unsigned long n   = 0;
    for (const auto &c : sim.contacts())
      n += specimen_.body_grain[sim.particles.body[c.i]] !=
           specimen_.body_grain[sim.particles.body[c.j]];
    return 2.0 * n / std::max(1u, specimen_.n_grains());
  }
} // namespace rockfill::cases
