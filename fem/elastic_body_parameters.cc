// Declaration, parsing and validation of ElasticBodyParameters.
#include <fem/elastic_body_parameters.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <sstream>

namespace rockfill::fem
{
  namespace
  {
    // "x_min|x_max|y_min|y_max[|z_min|z_max]"
    template <int dim>
    std::string
    face_names()
    {
      std::string names;
      for (unsigned int id = 0; id < 2 * dim; ++id)
        names +=
          (id == 0 ? "" : "|") + ElasticBodyParameters<dim>::face_name(id);
      return names;
    }

    template <int dim>
    std::string
    point_string(const dealii::Point<dim> &p)
    {
      std::ostringstream s;
      for (unsigned int d = 0; d < dim; ++d)
        s << (d == 0 ? "" : ", ") << p[d];
      return s.str();
    }

    template <int dim>
    dealii::Point<dim>
    parse_point(const std::string &text)
    {
      const auto         parts = dealii::Utilities::split_string_list(text);
      dealii::Point<dim> p;
      for (unsigned int d = 0; d < dim; ++d)
        p[d] = dealii::Utilities::string_to_double(parts[d]);
      return p;
    }

    template <int dim>
    std::vector<dealii::types::boundary_id>
    parse_faces(const std::string &text)
    {
      std::vector<dealii::types::boundary_id> ids;
      for (const auto &name : dealii::Utilities::split_string_list(text))
        ids.push_back(ElasticBodyParameters<dim>::face_id(name));
      return ids;
    }

    template <int dim>
    std::string
    faces_string(const std::vector<dealii::types::boundary_id> &ids)
    {
      std::string s;
      for (const auto id : ids)
        s +=
          (s.empty() ? "" : ", ") + ElasticBodyParameters<dim>::face_name(id);
      return s;
    }
  } // namespace

  template <int dim>
  ElasticBodyParameters<dim>::ElasticBodyParameters()
  {
    // A side wall: 20 mm thick along x, 200 mm tall along y (and 200 mm deep
    // along z in 3D), facing +x.
    lower_corner_m[0] = -0.02;
    upper_corner_m[0] = 0.;
    subdivisions[0]   = 2;
    for (unsigned int d = 1; d < dim; ++d)
      {
        lower_corner_m[d] = 0.;
        upper_corner_m[d] = 0.2;
        subdivisions[d]   = 20;
      }
    contact_face  = 1;   // x_max
    clamped_faces = {2}; // y_min
  }

  template <int dim>
  std::string
  ElasticBodyParameters<dim>::face_name(const dealii::types::boundary_id id)
  {
    AssertThrow(id < 2 * dim,
                dealii::ExcMessage("No face with boundary id " +
                                   std::to_string(id) + " in " +
                                   std::to_string(dim) + "D"));
    const char axis[] = {'x', 'y', 'z'};
    return std::string(1, axis[id / 2]) + (id % 2 == 0 ? "_min" : "_max");
  }

  template <int dim>
  dealii::types::boundary_id
  ElasticBodyParameters<dim>::face_id(const std::string &name)
  {
    for (unsigned int id = 0; id < 2 * dim; ++id)
      if (face_name(id) == name)
        return id;
    AssertThrow(false,
                dealii::ExcMessage("Unknown face name '" + name +
                                   "'; allowed: " + face_names<dim>()));
    return 0;
  }

  template <int dim>
  void
  ElasticBodyParameters<dim>::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    const ElasticBodyParameters<dim> defaults;
    const std::string                faces = face_names<dim>();

    prm.declare_entry("Name",
                      defaults.name,
                      Anything(),
                      "Name of the body, used in output file names (not "
                      "empty).");

    prm.enter_subsection("Geometry");
    {
      prm.declare_entry("Lower corner",
                        point_string(defaults.lower_corner_m),
                        List(Double(), dim, dim),
                        "Lower corner of the axis-aligned box, one coordinate "
                        "per axis (m).");
      prm.declare_entry("Upper corner",
                        point_string(defaults.upper_corner_m),
                        List(Double(), dim, dim),
                        "Upper corner of the box (m); every coordinate must "
                        "exceed the lower corner's.");
      prm.declare_entry("Contact face",
                        face_name(defaults.contact_face),
                        Selection(faces),
                        "The face the DEM touches: point forces are applied "
                        "and displacements read back there. x_min, x_max, "
                        "y_min, y_max, z_min, z_max are the faces with "
                        "outward normal -x, +x, -y, +y, -z, +z (boundary ids "
                        "0 to 5).");
    }
    prm.leave_subsection();

    prm.enter_subsection("Mesh");
    {
      std::string subdivisions;
      for (unsigned int d = 0; d < dim; ++d)
        subdivisions +=
          (d == 0 ? "" : ", ") + std::to_string(defaults.subdivisions[d]);
      prm.declare_entry("Subdivisions",
                        subdivisions,
                        List(Integer(1, 100000), dim, dim),
                        "Cells along each axis before refinement (>= 1). "
                        "Near-square cells are best.");
      prm.declare_entry("Global refinements",
                        std::to_string(defaults.n_global_refinements),
                        Integer(0, 10),
                        "Uniform refinements of the subdivided box; each "
                        "halves the cell size.");
      prm.declare_entry("Finite element degree",
                        std::to_string(defaults.fe_degree),
                        Integer(1, 2),
                        "Degree of the Lagrange elements: 1 (Q1) or 2 (Q2, "
                        "mid-side nodes on the contact face).");
    }
    prm.leave_subsection();

    prm.enter_subsection("Material");
    {
      prm.declare_entry("Young's modulus",
                        dealii::Utilities::to_string(
                          defaults.youngs_modulus_Pa),
                        Double(1., 1e13),
                        "Young's modulus E of the isotropic linear-elastic "
                        "material (Pa). Steel: 200e9.");
      prm.declare_entry("Poisson's ratio",
                        dealii::Utilities::to_string(defaults.poissons_ratio),
                        Double(-0.9, 0.49),
                        "Poisson's ratio nu (dimensionless). Steel: 0.3. The "
                        "displacement formulation locks as nu -> 0.5.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Supports");
    {
      const std::string doc_tail =
        " Comma-separated face names (" + faces + "), may be empty.";
      prm.declare_entry("Fixed faces",
                        faces_string<dim>(defaults.fixed_faces),
                        List(Selection(faces), 0, 2 * dim),
                        "Faces held fully, u = 0 (e.g. the back of a slab)." +
                          doc_tail);
      prm.declare_entry("Roller faces",
                        faces_string<dim>(defaults.roller_faces),
                        List(Selection(faces), 0, 2 * dim),
                        "Faces held in their normal direction only, u.n = 0." +
                          doc_tail);
      prm.declare_entry("Clamped faces",
                        faces_string<dim>(defaults.clamped_faces),
                        List(Selection(faces), 0, 2 * dim),
                        "End faces of the wall (perpendicular to the contact "
                        "face) held fully, u = 0, as a cantilever's root." +
                          doc_tail);
    }
    prm.leave_subsection();

    prm.enter_subsection("Linear solver");
    LinearSolverParameters::declare_parameters(prm);
    prm.leave_subsection();
  }

  template <int dim>
  void
  ElasticBodyParameters<dim>::parse_parameters(dealii::ParameterHandler &prm)
  {
    name = prm.get("Name");

    prm.enter_subsection("Geometry");
    lower_corner_m = parse_point<dim>(prm.get("Lower corner"));
    upper_corner_m = parse_point<dim>(prm.get("Upper corner"));
    contact_face   = face_id(prm.get("Contact face"));
    prm.leave_subsection();

    prm.enter_subsection("Mesh");
    {
      const auto parts =
        dealii::Utilities::split_string_list(prm.get("Subdivisions"));
      for (unsigned int d = 0; d < dim; ++d)
        subdivisions[d] = dealii::Utilities::string_to_int(parts[d]);
    }
    n_global_refinements = prm.get_integer("Global refinements");
    fe_degree            = prm.get_integer("Finite element degree");
    prm.leave_subsection();

    prm.enter_subsection("Material");
    youngs_modulus_Pa = prm.get_double("Young's modulus");
    poissons_ratio    = prm.get_double("Poisson's ratio");
    prm.leave_subsection();

    prm.enter_subsection("Supports");
    fixed_faces   = parse_faces<dim>(prm.get("Fixed faces"));
    roller_faces  = parse_faces<dim>(prm.get("Roller faces"));
    clamped_faces = parse_faces<dim>(prm.get("Clamped faces"));
    prm.leave_subsection();

    prm.enter_subsection("Linear solver");
    linear_solver.parse_parameters(prm);
    prm.leave_subsection();

    validate();
  }

  template <int dim>
  void
  ElasticBodyParameters<dim>::validate() const
  {
    const std::string who = "Elastic body '" + name + "': ";
    AssertThrow(!name.empty(),
                dealii::ExcMessage("Elastic body: 'Name' is empty; give the "
                                   "body a name for its output files"));
    for (unsigned int d = 0; d < dim; ++d)
      AssertThrow(
        upper_corner_m[d] > lower_corner_m[d],
        dealii::ExcMessage(
          who + "Geometry/'Upper corner' = (" + point_string(upper_corner_m) +
          ") m must exceed 'Lower "
          "corner' = (" +
          point_string(lower_corner_m) +
          ") m along every axis; it does not along axis " + std::to_string(d)));
    AssertThrow(contact_face < 2 * dim,
                dealii::ExcMessage(who + "Geometry/'Contact face' = " +
                                   std::to_string(contact_face) +
                                   " is not a boundary id in [0, " +
                                   std::to_string(2 * dim - 1) + "]"));
    AssertThrow(*std::min_element(subdivisions.begin(), subdivisions.end()) >=
                  1,
                dealii::ExcMessage(who + "Mesh/'Subdivisions' must be >= 1 "
                                         "along every axis"));
    AssertThrow(fe_degree == 1 || fe_degree == 2,
                dealii::ExcMessage(who + "Mesh/'Finite element degree' = " +
                                   std::to_string(fe_degree) +
                                   " is not 1 or 2"));
    AssertThrow(youngs_modulus_Pa > 0,
                dealii::ExcMessage(
                  who + "Material/'Young's modulus' = " +
                  dealii::Utilities::to_string(youngs_modulus_Pa) +
                  " Pa must be positive"));
    AssertThrow(poissons_ratio > -1 && poissons_ratio < 0.5,
                dealii::ExcMessage(
                  who + "Material/'Poisson's ratio' = " +
                  dealii::Utilities::to_string(poissons_ratio) +
                  " must lie in (-1, 0.5)"));

    // Each face carries at most one support, the contact face none.
    std::vector<int>                               support_of_face(2 * dim, -1);
    const std::vector<dealii::types::boundary_id> *lists[] = {&fixed_faces,
                                                              &roller_faces,
                                                              &clamped_faces};
    const char *list_names[] = {"Fixed faces", "Roller faces", "Clamped faces"};
    for (unsigned int l = 0; l < 3; ++l)
      for (const auto id : *lists[l])
        {
          AssertThrow(id < 2 * dim,
                      dealii::ExcMessage(
                        who + "Supports/'" + list_names[l] +
                        "' holds boundary id " + std::to_string(id) +
                        ", not a face in " + std::to_string(dim) + "D"));
          AssertThrow(support_of_face[id] < 0,
                      dealii::ExcMessage(
                        who + "face " + face_name(id) +
                        " is listed twice in "
                        "Supports ('" +
                        list_names[std::max(support_of_face[id], 0)] +
                        "' and '" + list_names[l] + "'); give it one support"));
          support_of_face[id] = l;
          AssertThrow(id != contact_face,
                      dealii::ExcMessage(
                        who + "Supports/'" + list_names[l] +
                        "' = " + faces_string<dim>(*lists[l]) +
                        " holds the contact face " + face_name(id) +
                        "; the contact face must be free to take the DEM "
                        "loads"));
        }
    for (const auto id : clamped_faces)
      AssertThrow(id / 2 != contact_face / 2,
                  dealii::ExcMessage(
                    who + "Supports/'Clamped faces' = " +
                    faces_string<dim>(clamped_faces) + " holds " +
                    face_name(id) + ", which is parallel to the contact face " +
                    face_name(contact_face) +
                    "; clamped faces are end faces of the wall (use 'Fixed "
                    "faces' for a back face)"));

    // Rigid-body motions are removed by one fully held face, or by rollers
    // whose normals span every axis (u_d = 0 on a face normal to d for every
    // d removes the translations, and the rotations, which are linear in the
    // in-face coordinates).
    bool well_posed = !fixed_faces.empty() || !clamped_faces.empty();
    if (!well_posed)
      {
        std::array<bool, dim> axis_held{};
        for (const auto id : roller_faces)
          axis_held[id / 2] = true;
        well_posed = std::all_of(axis_held.begin(),
                                 axis_held.end(),
                                 [](const bool b) { return b; });
      }
    AssertThrow(well_posed,
                dealii::ExcMessage(
                  who + "the supports (Fixed faces = '" +
                  faces_string<dim>(fixed_faces) + "', Roller faces = '" +
                  faces_string<dim>(roller_faces) + "', Clamped faces = '" +
                  faces_string<dim>(clamped_faces) +
                  "') leave a rigid-body motion free; fix or clamp a face, or "
                  "put rollers on faces normal to every axis"));
  }

  template <int dim>
  double
  ElasticBodyParameters<dim>::thickness_m() const
  {
    return extent_m(contact_face / 2);
  }

  template <int dim>
  double
  ElasticBodyParameters<dim>::extent_m(const unsigned int d) const
  {
    return upper_corner_m[d] - lower_corner_m[d];
  }

  template struct ElasticBodyParameters<2>;
  template struct ElasticBodyParameters<3>;
} // namespace rockfill::fem
