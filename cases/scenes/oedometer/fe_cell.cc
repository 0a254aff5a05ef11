// The FE cell of the coupled oedometer: four deformable FE bodies in place
// of the specimen's rigid walls, coupled two-way to the DEM.
#include <cases/input/parameter_binding.h>
#include <cases/scenes/oedometer/fe_cell.h>

#include <cases/input/input_error.h>
#include <cases/io/plot.h>
#include <cases/run/servo_hold.h>
#include <cases/run/stop_signals.h>

#include <coupling/checkpoint.h>

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/set.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace rockfill::cases
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    using FaceId           = dealii::types::boundary_id;
    constexpr FaceId x_min = 0, x_max = 1, y_min = 2, y_max = 3;

    /// cells along a length for a target element size (at least one)
    unsigned int
    cells(const double length, const double size)
    {
      return std::max(
        1u, static_cast<unsigned int>(std::ceil(length / size - 1e-9)));
    }

    /// outward deflection of a face node: -U.n (n points into the DEM)
    double
    outward(const coupling::FeWall::NodeState &s, const dem::Vec<2> &n)
    {
      return -(s.displacement[0] * n.x() + s.displacement[1] * n.y());
    }
  } // namespace

  FeCell::~FeCell()
  {
    // the coupler's hook stays in the specimen's simulation: it finds the
    // coupler gone; the bodies go before MPI/PETSc are finalised
    coupler_.reset();
    bodies_.clear();
    mpi_.reset();
  }

  void
  FeCell::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("fe walls");
    bind_parameter(prm,
                   "Young's modulus",
                   p_.walls.youngs_modulus,
                   "E of the side walls, base and top platen (Pa; steel 200e9, "
                   "aluminium 70e9, PMMA 3e9)",
                   Patterns::Double(1e5, 1e13));
    bind_parameter(prm,
                   "Poisson's ratio",
                   p_.walls.poissons_ratio,
                   "nu of the FE bodies (plane strain)",
                   Patterns::Double(0.0, 0.49));
    bind_parameter(prm,
                   "side wall thickness",
                   p_.walls.side_thickness,
                   "Thickness of each side wall (m)",
                   Patterns::Double(1e-4, 10.0));
    bind_parameter(prm,
                   "base thickness",
                   p_.walls.base_thickness,
                   "Thickness of the base (m)",
                   Patterns::Double(1e-4, 10.0));
    bind_parameter(prm,
                   "platen thickness",
                   p_.walls.platen_thickness,
                   "Thickness of the top platen (m); it is driven by the "
                   "servo at its back face",
                   Patterns::Double(1e-4, 10.0));
    bind_parameter(prm,
                   "side wall supports",
                   p_.walls.side_supports,
                   "clamped ends: each side wall is a plate held fully at its "
                   "bottom and top ends (bending); clamped base: a cantilever "
                   "held at its bottom end; back face: a liner held on its "
                   "outer face by a rigid frame (compression only)",
                   Patterns::Selection("clamped ends|clamped base|back face"));
    bind_parameter(prm,
                   "base supports",
                   p_.walls.base_supports,
                   "back face: the base rests on a rigid floor (held on its "
                   "lower face); clamped ends: a plate held at its two ends",
                   Patterns::Selection("back face|clamped ends"));
    bind_parameter(prm,
                   "element size",
                   p_.walls.element_size,
                   "Target cell size of the FE meshes before refinement (m); "
                   "at least one cell across each thickness",
                   Patterns::Double(1e-4, 10.0));
    bind_parameter(
      prm,
      "global refinements",
      p_.walls.refinements,
      "Uniform refinements of the FE meshes (each halves the cell size)",
      Patterns::Integer(0, 6));
    bind_parameter(prm,
                   "finite element degree",
                   p_.walls.degree,
                   "1 or 2 (Q1/Q2); the DEM sees one segment per face segment "
                   "(degree 1) or two (degree 2)",
                   Patterns::Integer(1, 2));
    prm.enter_subsection("Linear solver");
    fem::LinearSolverParameters::declare_parameters(prm);
    prm.leave_subsection();
    prm.leave_subsection();
    prm.enter_subsection("coupling");
    coupling::CouplingParameters::declare_parameters(prm);
    bind_parameter(prm,
                   "stage residual tolerance",
                   p_.residual_tolerance,
                   "A loading stage also waits until the relative coupling "
                   "residual |U~ - U|/|U~| of the last exchange is below this",
                   Patterns::Double(1e-12, 1.0));
    prm.leave_subsection();
  }

  void
  FeCell::parse_parameters(ParameterHandler &prm, ErrorList &errors)
  {
    prm.enter_subsection("fe walls");
    prm.enter_subsection("Linear solver");
    try
      {
        p_.walls.solver.parse_parameters(prm);
      }
    catch (const std::exception &e)
      {
        errors.add(std::string("fe walls/Linear solver: ") + e.what());
      }
    prm.leave_subsection();
    prm.leave_subsection();
    prm.enter_subsection("coupling");
    try
      {
        p_.coupling.parse_parameters(prm);
      }
    catch (const std::exception &e)
      {
        errors.add(std::string("coupling: ") + e.what());
      }
    prm.leave_subsection();
  }

  void
  FeCell::attach(Specimen &specimen, const CellSettings &settings)
  {
    specimen_ = &specimen;
    settings_ = settings;
  }

  void
  FeCell::build(RunContext &)
  {
    build_cell(false);
  }

  void
  FeCell::build_cell(const bool restoring)
  {
    start_mpi();
    auto &sim = specimen_->sim;
    if (!restoring)
      {
        faces_.x_l = sim.walls[left_wall].a.x();
        faces_.x_r = sim.walls[right_wall].a.x();
        faces_.y_b = sim.walls[bottom_wall].a.y();
        faces_.y_t = sim.walls[top_wall].a.y();
      }
    set_body_parameters();
    for (auto &p : body_p_)
      {
        try
          {
            p.validate();
          }
        catch (const std::exception &e)
          {
            throw InputError("fe walls: body '" + p.name + "': " + e.what());
          }
        bodies_.push_back(
          std::make_unique<fem::ElasticBody<2>>(p, MPI_COMM_WORLD));
        bodies_.back()->setup();
      }
    if (!restoring)
      park_rigid_walls();
    couple_walls(restoring);
    start_servo();
    // the new walls' stiffness enters the critical time step; the
    // neighbour list is rebuilt for the new walls at the next step (a
    // checkpoint's model has done both)
    if (!restoring)
      sim.properties_changed();
    // containment and finiteness, checked every 100 steps
    sim.end_of_step_hooks.push_back([this](dem::Simulation<2> &) {
      if (++steps_since_check_ >= 100)
        {
          steps_since_check_ = 0;
          check_containment();
        }
    });
    describe_cell();
    profiles_.side   = CsvTable({"stage",
                                 "target_stress_Pa",
                                 "y_m",
                                 "left_deflection_m",
                                 "right_deflection_m",
                                 "mean_deflection_m",
                                 "left_normal_stress_Pa",
                                 "right_normal_stress_Pa",
                                 "mean_normal_stress_Pa"});
    profiles_.platen = CsvTable({"stage",
                                 "target_stress_Pa",
                                 "x_m",
                                 "platen_deflection_m",
                                 "base_deflection_m",
                                 "platen_normal_stress_Pa",
                                 "base_normal_stress_Pa"});
  }

  void
  FeCell::start_mpi()
  {
    // MPI and PETSc for the FE bodies: this cell only
    static int    argc   = 1;
    static char   name[] = "rockfill";
    static char  *args[] = {name, nullptr};
    static char **argv   = args;
    mpi_ =
      std::make_unique<dealii::Utilities::MPI::MPI_InitFinalize>(argc, argv, 1);
    // PETSc's initialisation (through deal.II) left SIGINT and SIGTERM
    // with their default action: the run's stop handler again
    restore_stop_handlers();
  }

  void
  FeCell::set_body_parameters()
  {
    const WallSettings &ws  = p_.walls;
    const double        x_l = faces_.x_l, x_r = faces_.x_r, y_b = faces_.y_b,
                 y_t = faces_.y_t;
    const double ts = ws.side_thickness, tb = ws.base_thickness,
                 tp = ws.platen_thickness;
    auto body       = [&](const std::string &nm,
                    double             x0,
                    double             y0,
                    double             x1,
                    double             y1,
                    FaceId             contact) {
      fem::ElasticBodyParameters<2> p;
      p.name           = nm;
      p.lower_corner_m = dealii::Point<2>(x0, y0);
      p.upper_corner_m = dealii::Point<2>(x1, y1);
      p.subdivisions   = {
          {cells(x1 - x0, ws.element_size), cells(y1 - y0, ws.element_size)}};
      p.n_global_refinements = ws.refinements;
      p.fe_degree            = ws.degree;
      p.contact_face         = contact;
      p.fixed_faces.clear();
      p.clamped_faces.clear();
      p.roller_faces.clear();
      p.youngs_modulus_Pa = ws.youngs_modulus;
      p.poissons_ratio    = ws.poissons_ratio;
      p.linear_solver     = ws.solver;
      return p;
    };
    // the platen first: the base follows it within the same step
    body_p_.push_back(body("platen", x_l, y_t, x_r, y_t + tp, y_min));
    body_p_.back().fixed_faces = {y_max}; // driven at its back face
    body_p_.push_back(body("base", x_l, y_b - tb, x_r, y_b, y_max));
    if (ws.base_supports == "back face")
      body_p_.back().fixed_faces = {y_min};
    else
      body_p_.back().clamped_faces = {x_min, x_max};
    const double ys0 = y_b - tb, ys1 = y_t + tp;
    body_p_.push_back(body("left_wall", x_l - ts, ys0, x_l, ys1, x_max));
    body_p_.push_back(body("right_wall", x_r, ys0, x_r + ts, ys1, x_min));
    for (unsigned k = 2; k < 4; ++k)
      {
        auto &p = body_p_[k];
        if (ws.side_supports == "back face")
          p.fixed_faces = {k == 2 ? x_min : x_max};
        else if (ws.side_supports == "clamped base")
          p.clamped_faces = {y_min};
        else
          p.clamped_faces = {y_min, y_max};
      }
  }

  void
  FeCell::park_rigid_walls()
  {
    // the rigid cell walls are disabled by moving them far away (the
    // coupled walls must not be reordered once coupled; indices stay)
    auto        &sim = specimen_->sim;
    const double W   = faces_.x_r - faces_.x_l;
    first_fe_wall_   = static_cast<unsigned int>(sim.walls.size());
    for (unsigned i = 0; i < first_fe_wall_; ++i)
      {
        auto             &w = sim.walls[i];
        const dem::Vec<2> away(0.0, -1e3 * (W + 1.0));
        w.a += away;
        w.b += away;
        w.motion = dem::WallMotion::velocity;
        w.velocity.setZero();
        w.follows = -1;
      }
  }

  void
  FeCell::couple_walls(const bool restoring)
  {
    auto &sim = specimen_->sim;
    coupler_  = std::make_unique<coupling::Coupler>(sim, p_.coupling);
    const dem::LinearContact law = settings_.wall_law;
    // a checkpoint's model has the segments already (with their state):
    // the walls take them over, in the same order
    unsigned int next_wall = first_fe_wall_;
    auto         couple    = [&](fem::ElasticBody<2> &b) -> coupling::FeWall            &{
      if (!restoring)
        return coupler_->add_wall(b, law);
      coupling::FeWall &w = coupler_->reattach_wall(b, law, next_wall);
      next_wall += w.n_segments();
      return w;
    };
    fe_.platen = &couple(*bodies_[0]);
    fe_.base   = &couple(*bodies_[1]);
    fe_.left   = &couple(*bodies_[2]);
    fe_.right  = &couple(*bodies_[3]);
    if (restoring && next_wall != sim.walls.size())
      throw std::runtime_error(
        "the checkpoint's model has " + std::to_string(sim.walls.size()) +
        " walls, the FE cell " + std::to_string(next_wall) +
        " (scene or program changed?)");
  }

  void
  FeCell::start_servo()
  {
    const CellSettings &s             = settings_;
    fe_.platen->servo().enabled       = true;
    fe_.platen->servo().gain_factor   = s.both_platens ? 0.5 * s.gain : s.gain;
    fe_.platen->servo().max_speed     = s.max_speed;
    fe_.platen->servo().response_time = s.servo_response;
    fe_.platen->servo().target_stress_Pa = s.prep_stress;
    if (s.both_platens)
      fe_.base->follow(fe_.platen, -1.0);
  }

  void
  FeCell::describe_cell()
  {
    const WallSettings &ws = p_.walls;
    cell_json_             = Json::object();
    JsonNode cell(cell_json_);
    cell.set("type", "four FE bodies (deal.II, plane strain), coupled");
    cell.set("coupling", coupler_->description());
    cell.set("youngs_modulus_Pa", ws.youngs_modulus);
    cell.set("poissons_ratio", ws.poissons_ratio);
    cell.set("side_wall_supports", ws.side_supports);
    cell.set("base_supports", ws.base_supports);
    JsonNode bj = cell["bodies"];
    bj.assign(Json::array());
    for (unsigned k = 0; k < bodies_.size(); ++k)
      {
        Json j           = Json::object();
        j["name"]        = (body_p_[k].name);
        j["thickness_m"] = (body_p_[k].thickness_m());
        j["dofs"]        = (static_cast<double>(bodies_[k]->n_dofs()));
        j["facets"]      = (coupler_->wall(k).n_segments());
        j["setup_s"]     = (bodies_[k]->statistics().setup_time_s);
        bj.push(j);
      }
  }

  void
  FeCell::check_containment() const
  {
    const auto  &p   = specimen_->sim.particles;
    const double dl  = fe_.left->max_deflection(),
                 dr  = fe_.right->max_deflection();
    const double top = faces_.y_t + fe_.platen->rigid_displacement().y() +
                       fe_.platen->max_deflection();
    const double bot = faces_.y_b + fe_.base->rigid_displacement().y() -
                       fe_.base->max_deflection();
    for (unsigned m = 0; m < p.n_members(); ++m)
      {
        const auto  &x = p.mx[m];
        const double r = p.radius[m];
        if (!std::isfinite(x.x()) || !std::isfinite(x.y()))
          throw dem::SimulationError("oedometer coupled: member " +
                                     std::to_string(m) +
                                     " has a non-finite position (the coupled "
                                     "system blew up); remedy: a "
                                     "smaller 'coupling/exchange interval', "
                                     "'coupling/relaxation = aitken' "
                                     "or a smaller time step");
        if (x.x() < faces_.x_l - dl - r || x.x() > faces_.x_r + dr + r ||
            x.y() < bot - r || x.y() > top + r)
          {
            std::ostringstream s;
            s << "oedometer coupled: member " << m << " escaped the cell at ("
              << x.x() << ", " << x.y() << ") m (cell faces x in ["
              << faces_.x_l - dl << ", " << faces_.x_r + dr << "], y in ["
              << bot << ", " << top << "] m; largest side wall deflection "
              << std::max(dl, dr) << " m against member radius " << r
              << " m): the walls deflect so much that members pass a platen's "
                 "end; "
                 "remedy: stiffer or thicker walls ('fe walls/Young's "
                 "modulus', "
                 "'fe walls/side wall thickness'), 'fe walls/side wall "
                 "supports = "
                 "back face', or a smaller 'coupling/exchange interval'";
            throw dem::SimulationError(s.str());
          }
      }
  }

  double
  FeCell::side_deflection(const coupling::FeWall &w,
                          const double            y0,
                          const double            y1) const
  {
    // tributary-weighted mean over the nodes within [y0, y1]
    double sum = 0, wsum = 0;
    for (const auto &s : w.node_states())
      if (s.reference[1] >= y0 - 1e-12 && s.reference[1] <= y1 + 1e-12)
        {
          sum += s.tributary_length_m * outward(s, w.normal());
          wsum += s.tributary_length_m;
        }
    return wsum > 0 ? sum / wsum : 0.0;
  }

  CellState
  FeCell::state() const
  {
    CellState    c;
    const double y_top  = faces_.y_t + fe_.platen->rigid_displacement().y();
    const double y_base = faces_.y_b + fe_.base->rigid_displacement().y();
    // specimen height between the mean platen faces (the faces deflect
    // away from the specimen by their mean deflections)
    c.height_m = (y_top - y_base) + fe_.platen->mean_deflection() +
                 fe_.base->mean_deflection();
    c.width_m = (faces_.x_r - faces_.x_l) +
                side_deflection(*fe_.left, y_base, y_top) +
                side_deflection(*fe_.right, y_base, y_top);
    const double t = dem::thickness_2d;
    c.top_stress_Pa =
      fe_.platen->compressive_force() / (fe_.platen->face_length() * t);
    c.bottom_stress_Pa =
      fe_.base->compressive_force() / (fe_.base->face_length() * t);
    c.lateral_stress_Pa =
      0.5 * (fe_.left->compressive_force() + fe_.right->compressive_force()) /
      (c.height_m * t);
    return c;
  }

  PipelineStage
  FeCell::run_to_stress(const std::string  &name,
                        const double        target,
                        const StageControl &control,
                        const StepHook     &every_step,
                        const RecordWish   &wants_record)
  {
    auto        &sim = specimen_->sim;
    const double t   = dem::thickness_2d;
    auto         top = [&] {
      return fe_.platen->compressive_force() / (fe_.platen->face_length() * t);
    };
    // the rigid scene's servo and hold (servo_and_hold()): the platen's
    // back face (and the base, which follows it) held still while the
    // specimen and the FE walls come to rest; the stage also waits for the
    // coupling residual
    ServoPlatens platens;
    platens.top_stress = [&](const dem::Simulation<2> &) { return top(); };
    platens.hold       = [&](const bool h) {
      fe_.platen->servo().enabled = !h;
      fe_.platen->set_rigid_velocity(dem::Vec<2>::Zero());
    };
    platens.also_done = [&](const dem::Simulation<2> &) {
      return coupler_->statistics().last_relative_residual <
             p_.residual_tolerance;
    };
    platens.criterion_text =
      "stress within tolerance, unbalanced ratio and coupling residual below "
      "tolerance";
    platens.status = [&](const bool held) {
      char buf[220];
      std::snprintf(
        buf,
        sizeof buf,
        "top %.4g Pa, base %.4g Pa, ratio %.2g, residual %.2g, side %.3g m%s",
        top(),
        fe_.base->compressive_force() / (fe_.base->face_length() * t),
        sim.diagnostics().unbalanced_ratio,
        coupler_->statistics().last_relative_residual,
        std::max(fe_.left->max_deflection(), fe_.right->max_deflection()),
        held ? ", held" : "");
      return std::string(buf);
    };
    if (resume_in_stage_)
      resume_in_stage_ = false; // the servo as the checkpoint left it
    else
      {
        fe_.platen->servo().target_stress_Pa = target;
        fe_.platen->servo().enabled          = true;
      }
    try
      {
        return servo_and_hold(sim,
                              name,
                              target,
                              platens,
                              settings_.stress_tolerance,
                              settings_.ratio_tolerance,
                              settings_.max_stage_duration,
                              control,
                              every_step,
                              wants_record);
      }
    catch (const coupling::CouplingError &e)
      {
        rethrow_with_remedies(e);
      }
  }

  void
  FeCell::rethrow_with_remedies(const coupling::CouplingError &e) const
  {
    // A facet step too large at the first exchanges is the walls' static
    // deflection under the load already on them: no smaller interval
    // reduces it. Bending side walls name their other remedies too.
    const std::string what = e.what();
    if (what.find("maximum facet step") == std::string::npos ||
        p_.walls.side_supports == "back face")
      throw e;
    throw coupling::CouplingError(
      what +
      "; at the first exchanges the step is the static bending "
      "of the side walls ('fe walls/side wall supports = " +
      p_.walls.side_supports +
      "') under the load already on them, which no smaller interval "
      "reduces: then use stiffer or thicker walls ('fe walls/Young's "
      "modulus', 'fe walls/side wall thickness') or 'fe walls/side wall "
      "supports = back face'");
  }

  void
  FeCell::save(std::ostream &out) const
  {
    boost::archive::binary_oarchive ar(out);
    // a checkpoint of the preparation (grain cycling): no cell yet
    bool has_cell = coupler_ != nullptr;
    ar  &has_cell;
    if (!has_cell)
      return;
    // the FE state is each rank's share; only rank 0 writes checkpoints
    const unsigned n_ranks =
      dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
    if (n_ranks > 1)
      throw std::runtime_error(
        "run checkpoints of scene type 'oedometer coupled' need one MPI "
        "rank (this run has " +
        std::to_string(n_ranks) + "); run it without mpirun to checkpoint it");
    ar &faces_.x_l &faces_.x_r &faces_.y_b &faces_
      .y_t &first_fe_wall_                 &steps_since_check_;
    ar                                     &vtu_written_;
    for (const CsvTable *t : {&profiles_.side, &profiles_.platen})
      ar & t->rows();
    std::ostringstream c;
    coupling::save_checkpoint(c, *coupler_);
    const std::string coupling_state = c.str();
    ar               &coupling_state;
  }

  void
  FeCell::load(std::istream &in, const bool in_stage)
  {
    boost::archive::binary_iarchive ar(in);
    bool                            has_cell = false;
    ar                             &has_cell;
    if (!has_cell)
      return; // the preparation's checkpoint: build() comes later
    ar &faces_.x_l &faces_.x_r &faces_.y_b &faces_.y_t &first_fe_wall_;
    unsigned long                                       steps_since_check = 0;
    ar                                                 &steps_since_check;
    std::set<std::string>                               vtu_written;
    ar                                                 &vtu_written;
    build_cell(true);
    steps_since_check_ = steps_since_check;
    vtu_written_       = std::move(vtu_written);
    for (CsvTable *t : {&profiles_.side, &profiles_.platen})
      {
        std::vector<std::vector<double>> rows;
        ar                              &rows;
        for (auto &r : rows)
          t->add_row(std::move(r));
      }
    std::string        coupling_state;
    ar                &coupling_state;
    std::istringstream c(coupling_state);
    coupling::load_checkpoint(c, *coupler_);
    resume_in_stage_ = in_stage;
  }

  std::vector<std::string>
  FeCell::extra_columns() const
  {
    return {"axial_strain_back_face",
            "platen_compliance_strain",
            "lateral_stress_fe_Pa",
            "max_side_wall_deflection_m",
            "max_platen_deflection_m",
            "max_base_deflection_m",
            "coupling_relative_residual",
            "relaxation_factor",
            "n_exchanges"};
  }

  void
  FeCell::measure_extra(const double h0, std::vector<double> &row) const
  {
    const double y_top  = faces_.y_t + fe_.platen->rigid_displacement().y();
    const double y_base = faces_.y_b + fe_.base->rigid_displacement().y();
    const double h_back = y_top - y_base;
    const double h      = state().height_m;
    // lateral stress from the FE nodal loads of the last interval: the
    // normal components of the consistent loads of both side walls over
    // the specimen height (2 h t)
    double f = 0;
    for (const auto *w : {fe_.left, fe_.right})
      for (const auto &s : w->node_states())
        f += -(s.nodal_load[0] * w->normal().x() +
               s.nodal_load[1] * w->normal().y());
    const auto &st = coupler_->statistics();
    row.push_back((h0 - h_back) / h0);
    row.push_back(
      (fe_.platen->mean_deflection() + fe_.base->mean_deflection()) / h0);
    row.push_back(0.5 * f / (h * dem::thickness_2d));
    row.push_back(
      std::max(fe_.left->max_deflection(), fe_.right->max_deflection()));
    row.push_back(fe_.platen->max_deflection());
    row.push_back(fe_.base->max_deflection());
    row.push_back(st.last_relative_residual);
    row.push_back(st.last_relaxation_factor);
    row.push_back(static_cast<double>(st.n_exchanges));
  }

  void
  FeCell::stage_end(RunContext &ctx, const unsigned stage, const double target)
  {
    // side walls: nodes sorted by height; both walls have the same mesh
    auto by_height = [](const coupling::FeWall &w, const unsigned axis) {
      auto s = w.node_states();
      std::sort(s.begin(), s.end(), [axis](const auto &a, const auto &b) {
        return a.reference[axis] < b.reference[axis];
      });
      return s;
    };
    const auto L = by_height(*fe_.left, 1), R = by_height(*fe_.right, 1);
    CsvTable   side(profiles_.side.columns());
    for (std::size_t a = 0; a < std::min(L.size(), R.size()); ++a)
      {
        const double dl               = outward(L[a], fe_.left->normal()),
                     dr               = outward(R[a], fe_.right->normal());
        const std::vector<double> row = {double(stage),
                                         target,
                                         L[a].reference[1],
                                         dl,
                                         dr,
                                         0.5 * (dl + dr),
                                         L[a].normal_stress_Pa,
                                         R[a].normal_stress_Pa,
                                         0.5 * (L[a].normal_stress_Pa +
                                                R[a].normal_stress_Pa)};
        side.add_row(row);
        profiles_.side.add_row(row);
      }
    const auto P = by_height(*fe_.platen, 0), B = by_height(*fe_.base, 0);
    CsvTable   plat(profiles_.platen.columns());
    for (std::size_t a = 0; a < std::min(P.size(), B.size()); ++a)
      {
        const std::vector<double> row = {double(stage),
                                         target,
                                         P[a].reference[0],
                                         outward(P[a], fe_.platen->normal()),
                                         outward(B[a], fe_.base->normal()),
                                         P[a].normal_stress_Pa,
                                         B[a].normal_stress_Pa};
        plat.add_row(row);
        profiles_.platen.add_row(row);
      }
    const std::string k = std::to_string(stage);
    ctx.output.write("side_walls_stage" + k + ".csv",
                     [&](std::ostream &o) { side.write(o); });
    ctx.output.write("platens_stage" + k + ".csv",
                     [&](std::ostream &o) { plat.write(o); });
    // FE snapshots (displacement, stress) for ParaView
    for (auto &b : bodies_)
      {
        b->write_vtu(ctx.output.path(), stage);
        const std::string pvd = b->parameters().name + ".pvd";
        if (vtu_written_.insert(pvd).second && !ctx.info.mpi_worker)
          ctx.output.add_written(pvd);
      }
  }

  void
  FeCell::finish(RunContext &ctx, const unsigned peak_stage)
  {
    ctx.output.write("side_wall_profiles.csv",
                     [&](std::ostream &o) { profiles_.side.write(o); });
    ctx.output.write("platen_profiles.csv",
                     [&](std::ostream &o) { profiles_.platen.write(o); });

    ctx.summary["cell"].assign(cell_json_);
    const auto &st  = coupler_->statistics();
    const auto  bal = coupler_->support_balance();
    JsonNode    c   = ctx.summary["coupling"];
    c.set("description", coupler_->description());
    c.set("exchange_interval", st.exchange_interval);
    c.set("relaxation", st.relaxation);
    c.set("n_exchanges", static_cast<double>(st.n_exchanges));
    c.set("min_relaxation_factor", st.min_relaxation_factor);
    c.set("max_relaxation_factor", st.max_relaxation_factor);
    c.set("max_force_mismatch", st.max_force_mismatch);
    c.set("last_relative_residual", st.last_relative_residual);
    c.set("max_facet_step_m", st.max_step_m);
    c.set("support_reaction_imbalance", bal.relative_imbalance);
    c.set("support_reactions_N",
          std::to_string(bal.reactions.x()) + ", " +
            std::to_string(bal.reactions.y()));
    c.set("exchange_wall_clock_s", st.total_exchange_time_s);
    c.set("fe_solve_wall_clock_s", st.total_fe_solve_time_s);
    // the FE cost per exchange and the exchanges' share of the loading
    // schedule's wall clock (results/throughput, written before this)
    const double n_ex = std::max(1.0, static_cast<double>(st.n_exchanges));
    c.set("exchange_wall_clock_per_exchange_s",
          st.total_exchange_time_s / n_ex);
    c.set("fe_solve_wall_clock_per_exchange_s",
          st.total_fe_solve_time_s / n_ex);
    const Json &loading = ctx.results()["throughput"]["wall_clock_s"].get();
    if (loading.is_number() && loading.get<double>() > 0.0)
      c.set("exchange_share_of_loading_wall_clock",
            st.total_exchange_time_s / loading.get<double>());

    // key figures at the peak stage: the compliance study's table
    JsonNode r        = ctx.results();
    double   max_side = 0, max_platen = 0;
    for (const auto &row : profiles_.side.rows())
      if (row[0] == peak_stage)
        max_side = std::max({max_side, row[3], row[4]});
    for (const auto &row : profiles_.platen.rows())
      if (row[0] == peak_stage)
        max_platen = std::max({max_platen, row[3], row[4]});
    r.set("max_side_wall_deflection_at_peak_m", max_side);
    r.set("max_platen_deflection_at_peak_m", max_platen);
    r.set("youngs_modulus_Pa", p_.walls.youngs_modulus);
    r.set("side_wall_thickness_m", p_.walls.side_thickness);

    if (ctx.info.plots)
      write_profile_plots(ctx, peak_stage);
  }

  void
  FeCell::write_profile_plots(RunContext &ctx, const unsigned peak_stage) const
  {
    std::string msg;
    bool        ok = true;
    PlotSpec    d{"wall_deflection.png",
               "Side walls: mean outward deflection at the loading stage ends",
               "outward deflection (m)",
               "height y (m)",
               {}};
    PlotSpec    l{"lateral_stress_profile.png",
               "Lateral stress along the height (FE nodal contact loads)",
               "lateral stress (Pa)",
               "height y (m)",
               {}};
    for (unsigned k = 1; k <= peak_stage; ++k)
      {
        const std::string f = "side_walls_stage" + std::to_string(k) + ".csv";
        d.series.push_back({f,
                            "mean_deflection_m",
                            "y_m",
                            "stage " + std::to_string(k),
                            "linespoints pt 7 ps 0.5"});
        l.series.push_back({f,
                            "mean_normal_stress_Pa",
                            "y_m",
                            "stage " + std::to_string(k),
                            "linespoints pt 7 ps 0.5"});
      }
    ok = make_plot(ctx.output, d, msg) && ok;
    ok = make_plot(ctx.output, l, msg) && ok;
    PlotSpec s{
      "strain_correction.png",
      "Axial strain: platen travel and corrected for the platen compliance",
      "axial strain",
      "axial stress (Pa)",
      {}};
    s.series.push_back({"stages_loading.csv",
                        "axial_strain_back_face",
                        "top_stress_Pa",
                        "platen travel (back faces), loading",
                        "linespoints pt 6"});
    s.series.push_back({"stages_loading.csv",
                        "axial_strain",
                        "top_stress_Pa",
                        "corrected (mean platen faces), loading",
                        "linespoints pt 7"});
    s.series.push_back({"stages_unloading.csv",
                        "axial_strain",
                        "top_stress_Pa",
                        "corrected, unloading",
                        "linespoints pt 5"});
    ok = make_plot(ctx.output, s, msg) && ok;
    PlotSpec m{"max_deflection.png",
               "Largest wall deflections against axial stress",
               "axial stress (Pa)",
               "deflection (m)",
               {}};
    m.series.push_back({"history.csv",
                        "top_stress_Pa",
                        "max_side_wall_deflection_m",
                        "side walls",
                        "points pt 7 ps 0.3"});
    m.series.push_back({"history.csv",
                        "top_stress_Pa",
                        "max_platen_deflection_m",
                        "top platen",
                        "points pt 6 ps 0.3"});
    m.series.push_back({"history.csv",
                        "top_stress_Pa",
                        "max_base_deflection_m",
                        "base",
                        "points pt 5 ps 0.3"});
    ok = make_plot(ctx.output, m, msg) && ok;
    if (!ok)
      ctx.summary["warnings"].push(msg);
  }
} // namespace rockfill::cases
