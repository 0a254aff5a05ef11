// The metrics of a study: CSV tables read back, the errors of a
// loading-unloading curve against the reference one, relative differences
// of scalars, and the Pareto front of (time, error).
#include <cases/study/study.h>

#include <cases/io/csv.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <stdexcept>

namespace rockfill::cases
{
  // ---------------------------------------------------------------------
  // CSV tables
  // ---------------------------------------------------------------------
  std::size_t
  CsvData::column(const std::string &name) const
  {
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == name)
        return k;
    throw std::runtime_error("column '" + name + "' not found");
  }

  bool
  CsvData::has(const std::string &name) const
  {
    return std::find(columns.begin(), columns.end(), name) != columns.end();
  }

  CsvData
  CsvData::read(const std::string &path)
  {
    const CsvFile f = read_csv(path);
    CsvData       d;
    d.columns = f.columns;
    for (const auto &cells : f.rows)
      {
        std::vector<double> row;
        for (const auto &item : cells)
          {
            char        *end = nullptr;
            const double x   = std::strtod(item.c_str(), &end);
            row.push_back(end != item.c_str() ? x : std::nan(""));
          }
        row.resize(d.columns.size(), std::nan(""));
        d.rows.push_back(std::move(row));
      }
    return d;
  }

  // ---------------------------------------------------------------------
  // metrics
  // ---------------------------------------------------------------------
  std::vector<int>
  target_branches(const std::vector<double> &targets)
  {
    std::vector<int> b(targets.size(), 0);
    int              branch = 0, direction = 0;
    double           last = std::nan("");
    for (std::size_t k = 0; k < targets.size(); ++k)
      {
        const double t = targets[k];
        if (std::isfinite(last) && t != last)
          {
            const int dir = t > last ? 1 : -1;
            if (direction != 0 && dir != direction)
              ++branch;
            direction = dir;
          }
        b[k] = branch;
        last = t;
      }
    return b;
  }

  namespace
  {
    /// Branch index of every row: a new branch where the stage targets
    /// change direction (loading -> unloading -> reloading ...).
    std::vector<int>
    branches(const CsvData &d, const CurveMetricSpec &spec)
    {
      std::vector<int> b(d.rows.size(), 0);
      if (!d.has(spec.stage_column) || !d.has(spec.target_column))
        return b;
      const auto cs = d.column(spec.stage_column),
                 ct = d.column(spec.target_column);
      // the targets of the stages in stage order
      std::map<long, double> target;
      for (const auto &r : d.rows)
        if (std::isfinite(r[cs]))
          target.emplace(std::lround(r[cs]), r[ct]);
      std::vector<double> targets;
      for (const auto &[stage, t] : target)
        targets.push_back(t);
      const std::vector<int> stage_branch = target_branches(targets);
      std::map<long, int>    branch_of;
      std::size_t            i = 0;
      for (const auto &[stage, t] : target)
        branch_of[stage] = stage_branch[i++];
      for (std::size_t k = 0; k < d.rows.size(); ++k)
        if (std::isfinite(d.rows[k][cs]))
          b[k] = branch_of[std::lround(d.rows[k][cs])];
      return b;
    }
  } // namespace

  void
  curve_stress_error(const CsvData         &reference,
                     const CsvData         &variant,
                     const CurveMetricSpec &spec,
                     CurveError            &e)
  {
    const auto rx = reference.column(spec.strain_column),
               ry = reference.column(spec.stress_column);
    const auto vx = variant.column(spec.strain_column),
               vy = variant.column(spec.stress_column);
    // the reference branches, points sorted by strain
    const auto rb = branches(reference, spec), vb = branches(variant, spec);
    std::map<int, std::vector<std::pair<double, double>>> ref;
    for (std::size_t k = 0; k < reference.rows.size(); ++k)
      {
        const auto &r = reference.rows[k];
        if (std::isfinite(r[rx]) && std::isfinite(r[ry]))
          ref[rb[k]].emplace_back(r[rx], r[ry]);
      }
    for (auto &[b, pts] : ref)
      std::stable_sort(pts.begin(),
                       pts.end(),
                       [](const auto &a, const auto &c) {
                         return a.first < c.first;
                       });
    double sum_d2 = 0.0, sum_r2 = 0.0, max_d = 0.0, max_r = 0.0;
    e.n_matched = e.n_outside = 0;
    for (std::size_t k = 0; k < variant.rows.size(); ++k)
      {
        const auto &r  = variant.rows[k];
        const auto  it = ref.find(vb[k]);
        if (!std::isfinite(r[vx]) || !std::isfinite(r[vy]) || it == ref.end() ||
            it->second.size() < 2 || r[vx] < it->second.front().first ||
            r[vx] > it->second.back().first)
          {
            ++e.n_outside;
            continue;
          }
        const auto &pts = it->second;
        // first reference point with strain >= eps (linear interpolation)
        const auto hi = std::lower_bound(pts.begin(),
                                         pts.end(),
                                         r[vx],
                                         [](const auto &p, const double x) {
                                           return p.first < x;
                                         });
        double     s_ref;
        if (hi == pts.begin() || hi->first == r[vx])
          s_ref = hi->second; // a reference point itself: exact
        else
          {
            const auto   lo = hi - 1;
            const double w  = hi->first > lo->first ?
                                (r[vx] - lo->first) / (hi->first - lo->first) :
                                1.0;
            s_ref           = lo->second + w * (hi->second - lo->second);
          }
        const double d = r[vy] - s_ref;
        sum_d2 += d * d;
        sum_r2 += s_ref * s_ref;
        max_d = std::max(max_d, std::abs(d));
        max_r = std::max(max_r, std::abs(s_ref));
        ++e.n_matched;
      }
    const double nan = std::nan("");
    e.stress_l2 =
      sum_r2 > 0 ? std::sqrt(sum_d2 / sum_r2) : (e.n_matched ? 0.0 : nan);
    e.stress_max_Pa = e.n_matched ? max_d : nan;
    e.stress_max    = max_r > 0 ? max_d / max_r : (e.n_matched ? 0.0 : nan);
  }

  void
  curve_stage_error(const CsvData         &reference,
                    const CsvData         &variant,
                    const CurveMetricSpec &spec,
                    CurveError            &e)
  {
    const auto rs = reference.column(spec.stage_column),
               rx = reference.column(spec.strain_column);
    const auto vs = variant.column(spec.stage_column),
               vx = variant.column(spec.strain_column);
    std::map<long, double> ref;
    for (const auto &r : reference.rows)
      ref[std::lround(r[rs])] = r[rx];
    double sum_d2 = 0.0, sum_r2 = 0.0, max_d = 0.0, max_r = 0.0;
    e.n_stages = 0;
    for (const auto &r : variant.rows)
      {
        const auto it = ref.find(std::lround(r[vs]));
        if (it == ref.end() || !std::isfinite(r[vx]) ||
            !std::isfinite(it->second))
          continue;
        const double d = r[vx] - it->second;
        sum_d2 += d * d;
        sum_r2 += it->second * it->second;
        max_d = std::max(max_d, std::abs(d));
        max_r = std::max(max_r, std::abs(it->second));
        ++e.n_stages;
      }
    const double nan = std::nan("");
    e.strain_l2 =
      sum_r2 > 0 ? std::sqrt(sum_d2 / sum_r2) : (e.n_stages ? 0.0 : nan);
    e.strain_max     = max_r > 0 ? max_d / max_r : (e.n_stages ? 0.0 : nan);
    e.strain_max_abs = e.n_stages ? max_d : nan;
    // a variant that stopped early misses stages: not comparable
    if (e.n_stages < ref.size())
      e.strain_l2 = e.strain_max = e.strain_max_abs = nan;
  }

  double
  relative_difference(const double value, const double reference)
  {
    if (!std::isfinite(value) || !std::isfinite(reference))
      return std::nan("");
    return reference != 0.0 ? std::abs(value / reference - 1.0) :
                              std::abs(value);
  }

  std::vector<bool>
  pareto_front(const std::vector<double> &time,
               const std::vector<double> &error)
  {
    std::vector<bool> front(time.size(), false);
    for (std::size_t i = 0; i < time.size(); ++i)
      {
        if (!std::isfinite(time[i]) || !std::isfinite(error[i]))
          continue;
        bool dominated = false;
        for (std::size_t j = 0; j < time.size() && !dominated; ++j)
          dominated = j != i && std::isfinite(time[j]) &&
                      std::isfinite(error[j]) && time[j] <= time[i] &&
                      error[j] <= error[i] &&
                      (time[j] < time[i] || error[j] < error[i]);
        front[i] = !dominated;
      }
    return front;
  }
} // namespace rockfill::cases
