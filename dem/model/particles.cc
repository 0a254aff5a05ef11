// Bodies and member disks: construction, member update, load reduction.
#include <dem/model/particles.h>

#include <dem/core/parallel.h>

#include <algorithm>
#include <stdexcept>

namespace rockfill::dem
{
  template <int dim>
  unsigned
  Particles<dim>::add_body(const std::vector<V>      &centres,
                           const std::vector<double> &radii,
                           const double               density,
                           const OverlapTreatment     treatment)
  {
    if (!(density > 0.0))
      throw std::invalid_argument("body density must be positive");
    for (const double r : radii)
      if (!(r > 0.0))
        throw std::invalid_argument("member radius must be positive");
    const MassProperties<dim> p =
      clump_mass_properties<dim>(centres, radii, density, treatment);

    const unsigned b = n_bodies();
    x.push_back(p.centroid);
    q.push_back(Orientation{});
    v.push_back(V::Zero());
    w.push_back(R::zero());
    force.push_back(V::Zero());
    torque.push_back(R::zero());
    mass.push_back(p.mass);
    inv_mass.push_back(1.0 / p.mass);
    inertia.push_back(p.inertia);
    inv_inertia.push_back(1.0 / p.inertia);
    for (std::size_t i = 0; i < centres.size(); ++i)
      {
        mx.push_back(centres[i]);
        mv.push_back(V::Zero());
        mw.push_back(R::zero());
        offset.push_back(centres[i] - p.centroid); // body frame = world at q=0
        radius.push_back(radii[i]);
        body.push_back(b);
        body_mass.push_back(p.mass);
        mforce.push_back(V::Zero());
        mtorque.push_back(R::zero());
      }
    member_begin.push_back(n_members());
    return b;
  }

  template <int dim>
  unsigned
  Particles<dim>::add_body_state(const V                   &xb,
                                 const Orientation          qb,
                                 const V                   &vb,
                                 const Angular              wb,
                                 const std::vector<V>      &offsets,
                                 const std::vector<double> &radii,
                                 const double               density)
  {
    // mass properties are rotation invariant: take them at q = 0, then
    // place the body at xb with orientation qb
    std::vector<V> centres;
    for (const V &o : offsets)
      centres.push_back(xb + o);
    const unsigned b = add_body(centres, radii, density);
    if (offsets.size() == 1)
      {
        // a loose disk is its own centroid: at its member's centre, offset
        // exactly 0 (a saved offset of round-off size becomes a shift of the
        // body position by as much)
        x[b]                    = xb + R::rotate(qb, offsets[0]);
        offset[member_begin[b]] = V::Zero();
      }
    else
      {
        const V shift = x[b] - xb; // ~0 for offsets about the centroid
        x[b]          = xb;
        for (unsigned m = member_begin[b]; m < member_begin[b + 1]; ++m)
          offset[m] += shift;
      }
    q[b] = qb;
    v[b] = vb;
    w[b] = wb;
    return b;
  }

  template <int dim>
  void
  Particles<dim>::set_disk_radius(const unsigned b,
                                  const double   r,
                                  const double   density)
  {
    if (n_members_of(b) != 1)
      throw std::invalid_argument("set_disk_radius: body is not a loose disk");
    if (!(r > 0.0))
      throw std::invalid_argument("set_disk_radius: radius must be positive");
    const unsigned m = member_begin[b];
    radius[m]        = r;
    // m = rho pi r^2 t, I = m r^2/2   (docs/physics.md §3)
    const double fixed = inv_mass[b] == 0.0;
    mass[b]            = density * M_PI * r * r * thickness_2d;
    inertia[b]         = 0.5 * mass[b] * r * r;
    inv_mass[b]        = fixed ? 0.0 : 1.0 / mass[b];
    inv_inertia[b]     = fixed ? 0.0 : 1.0 / inertia[b];
    body_mass[m]       = mass[b];
  }

  template <int dim>
  unsigned
  Particles<dim>::add_disk(const V &centre, const double r, const double rho)
  {
    return add_body({centre}, {r}, rho);
  }

  template <int dim>
  void
  Particles<dim>::update_members(const unsigned b0,
                                 const unsigned b1,
                                 const double   h)
  {
    for (unsigned b = b0; b < b1; ++b)
      update_members_of(b, h);
  }

  template <int dim>
  void
  Particles<dim>::update_members(const double h)
  {
    parallel_for(n_bodies(),
                 [this, h](const unsigned b) { update_members(b, b + 1, h); });
  }

  template <int dim>
  void
  Particles<dim>::reduce_member_loads(const unsigned b0, const unsigned b1)
  {
    for (unsigned b = b0; b < b1; ++b)
      reduce_member_loads_of(b);
  }

  template <int dim>
  void
  Particles<dim>::reduce_member_loads()
  {
    parallel_for(n_bodies(),
                 [this](const unsigned b) { reduce_member_loads(b, b + 1); });
  }

  template <int dim>
  double
  Particles<dim>::max_radius() const
  {
    return radius.empty() ? 0.0 :
                            *std::max_element(radius.begin(), radius.end());
  }

  template <int dim>
  double
  Particles<dim>::kinetic_energy(const std::vector<V>       &vel,
                                 const std::vector<Angular> &spin) const
  {
    double e = 0.0;
    for (unsigned b = 0; b < n_bodies(); ++b)
      e += 0.5 * mass[b] * vel[b].squaredNorm() +
           0.5 * inertia[b] * R::norm(spin[b]) * R::norm(spin[b]);
    return e;
  }

  template class Particles<2>;
} // namespace rockfill::dem
