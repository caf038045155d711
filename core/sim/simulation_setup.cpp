// Simulation<D>: building particles from the case and compiling the pipeline.
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "core/error.hpp"
#include "core/fields.hpp"
#include "core/kernels/kernels.hpp"
#include "core/physics/lane_kernels.hpp"
#include "core/scene/fill.hpp"
#include "core/scene/hydrostatic.hpp"
#include "core/scene/initial_fields.hpp"
#include "core/sim/cancel.hpp"
#include "core/sim/simulation.hpp"

namespace liqsph {


template <int D>
Simulation<D>::Simulation(const CaseSpec& spec) : spec_(spec) {
  if (spec_.dimension != D) throw CaseError("/dimension", "dimension does not match the engine");
  if (!(spec_.spacing > 0)) throw CaseError("/spacing", "spacing must be positive");
  dx_ = spec_.spacing;
  h_ = spec_.smoothing_ratio * dx_;
  support_ = kernels::kernel_support(spec_.kernel);
  lo_ = to_vec<D>(spec_.domain_min);
  hi_ = to_vec<D>(spec_.domain_max);
  build_particles();
  compile_pipeline();
  if (spec_.initial_settling) settle(*spec_.initial_settling);
}

template <int D>
void Simulation<D>::build_particles() {
  std::map<std::string, int> material_index;
  for (std::size_t k = 0; k < spec_.materials.size(); ++k)
    material_index[spec_.materials[k].name] = static_cast<int>(k);
  std::string default_material;
  for (const auto& b : spec_.bodies)
    if (b.kind == BodyKind::Fluid) { default_material = b.material; break; }
  if (default_material.empty()) throw CaseError("/bodies", "the case has no fluid body");

  struct Pending {
    FilledParticle p;
    int material;
    ParticleKind kind;
    std::int32_t body = -1;  // index into spec.bodies
    Point velocity;
    double depth = 0.0;  // fluid: depth below the body's top along the vertical, m
    const InitialFields* initial = nullptr;  // the body's initial fields, if it names any
  };
  // Hydrostatic depth is measured along the vertical axis (the one with gravity's largest
  // non-periodic component) with that component only. A body force along the other axes (Poiseuille's drive, the
  // downslope component g sin(theta) of a tilted box) builds no pressure at the start: a
  // layer parallel to its bed starts from the infinite-slope state p = rho g cos(theta) d,
  // with p = 0 all along its free surface. (Measuring depth along g itself would put the
  // downstream surface of a 3 m layer on a 4.2 % slope 0.13 m "deep".)
  const Vec<D> g = hydrostatic_gravity();
  const double g_norm = g.norm();
  std::vector<std::unique_ptr<InitialFields>> initial;  // compiled expressions, per body
  std::vector<BoxShape> fluid_boxes;
  for (const auto& b : spec_.bodies)
    if (b.kind == BodyKind::Fluid) fluid_boxes.push_back(bounding_box(b.shape, D));
  std::vector<Pending> main_set;
  WallSet<D> walls;
  // Fluid is not built where a wall body stands (a pile inside the soil, a box wall
  // overlapping a fluid box): points inside a wall box, or within dx/2 of a wall circle's
  // disk, are left out, so fluid and wall particles never start closer than about dx/2.
  auto inside_wall = [&](const Point& x) {
    for (const auto& b : spec_.bodies) {
      if (b.kind != BodyKind::Wall) continue;
      if (const auto* box = std::get_if<BoxShape>(&b.shape)) {
        bool in = true;
        for (int d = 0; d < D; ++d) in = in && x[d] > box->min[d] && x[d] < box->max[d];
        if (in) return true;
      } else if (const auto* c = std::get_if<CircleShape>(&b.shape)) {
        double r2 = 0;
        for (int d = 0; d < D; ++d) r2 += (x[d] - c->center[d]) * (x[d] - c->center[d]);
        if (r2 < std::pow(c->radius + 0.5 * dx_, 2)) return true;
      }
    }
    return false;
  };
  for (std::size_t body_index = 0; body_index < spec_.bodies.size(); ++body_index) {
    const auto& body = spec_.bodies[body_index];
    const std::string& mname = body.material.empty() ? default_material : body.material;
    auto it = material_index.find(mname);
    if (it == material_index.end())
      throw CaseError(body.json_pointer + "/material", "unknown material '" + mname + "'");
    const auto filled = fill_body(body, D, dx_, spec_.periodic, fluid_boxes);
    const bool wall = body.kind == BodyKind::Wall;
    const InitialFields* fields = nullptr;
    if (body.initial && !wall) {
      initial.push_back(std::make_unique<InitialFields>(*body.initial, D, body.json_pointer + "/initial"));
      fields = initial.back().get();
    }
    // height of a point against gravity; the body's top is its highest particle plus dx/2
    auto height = [&](const FilledParticle& fp) { return g_norm > 0 ? -to_vec<D>(fp.x).dot(g) / g_norm : 0.0; };
    double top = -1e300;
    for (const auto& fp : filled) top = std::max(top, height(fp) + 0.5 * dx_);
    std::size_t placed = 0;
    for (const auto& fp : filled) {
      if ((++placed & 4095) == 0) poll_cancel();
      if (!wall && inside_wall(fp.x)) continue;
      if (wall) {
        walls.x.push_back(to_vec<D>(fp.x));
        walls.normal.push_back(to_vec<D>(fp.normal));
        walls.depth.push_back(fp.depth);
        walls.body.push_back(static_cast<std::int32_t>(body_index));
      }
      if (!wall || spec_.walls.sph_interaction)
        main_set.push_back({fp, it->second, wall ? ParticleKind::Wall : ParticleKind::Fluid,
                            static_cast<std::int32_t>(body_index), body.velocity, wall ? 0.0 : top - height(fp),
                            fields});
    }
  }
  const std::size_t total = main_set.size() + (spec_.walls.sph_interaction ? 0 : walls.x.size());
  if (static_cast<long>(total) > spec_.max_particles)
    throw CaseError("/numerics/max_particles", "the case makes " + std::to_string(total) +
                                                   " particles, more than the cap of " +
                                                   std::to_string(spec_.max_particles));

  P_.resize(main_set.size());
  body_of_id_.resize(main_set.size());
  for (std::size_t i = 0; i < main_set.size(); ++i) body_of_id_[i] = main_set[i].body;  // ids are main_set's order
  const double volume = std::pow(dx_, D);
  // Discrete hydrostatic balance (core/scene/hydrostatic.hpp): the exact Tait profile for
  // g / M, and m = rho V.
  const double g_lattice = balanced_gravity().norm();
  for (std::size_t i = 0; i < main_set.size(); ++i) {
    if ((i & 4095) == 4095) poll_cancel();
    const auto& s = main_set[i];
    const MaterialSpec& mat = spec_.materials[static_cast<std::size_t>(s.material)];
    P_.x[i] = to_vec<D>(s.p.x);
    const bool v_field = s.initial && s.initial->has_velocity();
    P_.v[i] = P_.v_eval[i] = to_vec<D>(v_field ? s.initial->velocity(s.p.x) : s.velocity);
    P_.B[i] = mat.density * mat.sound_speed * mat.sound_speed / mat.gamma;  // eq. 3.23
    // Hydrostatic start: invert the Tait EOS for p = rho0 |g| depth; a pressure field
    // given as an expression replaces it (and is inverted the same way).
    double p0 = spec_.hydrostatic_start && s.kind == ParticleKind::Fluid
                    ? tait_hydrostatic_pressure(mat.density, P_.B[i], mat.gamma, g_lattice, s.depth)
                    : 0.0;
    if (s.initial && s.initial->has_pressure()) {
      p0 = s.initial->pressure(s.p.x);
      if (!(p0 > -P_.B[i]))
        throw CaseError(s.initial->pressure_pointer(), "pressure " + std::to_string(p0) + " Pa is at or below -B = " +
                                                 std::to_string(-P_.B[i]) + " Pa, where the Tait EOS has no density");
    }
    P_.rho[i] = P_.rho_eval[i] = tait_density(mat.density, P_.B[i], mat.gamma, p0);
    P_.rho0[i] = mat.density;
    P_.m[i] = P_.rho[i] * volume;  // walls: rho0 V until their pressure is extrapolated
    P_.gamma[i] = mat.gamma;
    P_.c0[i] = mat.sound_speed;
    P_.mu[i] = mat.dynamic_viscosity;
    P_.kind[i] = s.kind;
    P_.wall_normal[i] = to_vec<D>(s.p.normal);
    P_.wall_depth[i] = s.p.depth;
    P_.material[i] = s.material;
    if (s.kind == ParticleKind::Wall) ++wall_count_;
  }
  if (!spec_.walls.sph_interaction) wall_count_ = walls.x.size();

  try {
    grid_.configure(lo_, hi_, support_ * h_, spec_.periodic);
    if (!walls.x.empty()) {
      const double r0 = lennard_jones_cutoff(spec_.walls, dx_);
      walls.grid.configure(lo_, hi_, std::max(r0, 1.5 * dx_), spec_.periodic);
      walls.grid.build(walls.x);
      walls_ = std::move(walls);
    }
  } catch (const std::invalid_argument& e) {
    throw CaseError("/domain/periodic", e.what());
  } catch (const std::length_error& e) {
    throw CaseError("/domain", e.what());
  }
  reorder_by_cell();
}

// Hydrostatic depth is measured along the vertical axis (the one with gravity's largest
// non-periodic component) with that component only (see build_particles); the Fourtakas
// density diffusion takes its hydrostatic part from the same vector.
template <int D>
Vec<D> Simulation<D>::hydrostatic_gravity() const {
  Vec<D> g = Vec<D>::Zero();
  int vertical = 0;
  for (int d = 1; d < D; ++d)
    if (std::abs(spec_.gravity[d]) > std::abs(spec_.gravity[vertical])) vertical = d;
  if (!spec_.periodic[vertical]) g[vertical] = spec_.gravity[vertical];
  return g;
}

// The gravity the start's profile is built for: the hydrostatic one over the lattice's
// gradient moment M, so that the discrete pressure gradient of the profile carries the
// weight exactly (core/scene/hydrostatic.hpp).
template <int D>
Vec<D> Simulation<D>::balanced_gravity() const {
  return hydrostatic_gravity() / lattice_gradient_moment(spec_.kernel, D, spec_.smoothing_ratio);
}

template <int D>
void Simulation<D>::reorder_by_cell() {
  grid_.build(P_.x, wall_marks());
  P_.reorder(grid_.sorted());
  index_slots();
  list_epoch_running_ = false;  // the lists name slots
}

template <int D>
void Simulation<D>::index_slots() {
  fluid_.clear();
  strained_.clear();
  wall_slots_.clear();
  slot_of_id_.resize(P_.size());
  for (std::uint32_t i = 0; i < P_.size(); ++i) {
    if (P_.kind[i] == ParticleKind::Fluid) fluid_.push_back(i);
    else wall_slots_.push_back(i);
    // walls need their own e only when they do not borrow the fluid's (no_slip, above)
    if (need_strain_ && (P_.kind[i] == ParticleKind::Fluid || !no_slip_extrapolation_))
      strained_.push_back(i);
    slot_of_id_[static_cast<std::size_t>(P_.id[i])] = i;
  }
}

template <int D>
void Simulation<D>::compile_pipeline() {
  bool viscous = false;
  for (const auto& m : spec_.materials) viscous = viscous || m.viscous();
  const ViscosityForm form = spec_.viscosity.value_or(ViscosityForm::Morris);

  pair_mask_ = 0;
  if (spec_.density == DensityMethod::Continuity) pair_mask_ |= kContinuity;
  if (viscous) pair_mask_ |= form == ViscosityForm::Morris ? kViscMorris : kViscStress;
  if ((pair_mask_ & (kViscMorris | kViscStress)) && wall_count_ > 0 && spec_.walls.sph_interaction &&
      spec_.walls.no_slip == NoSlip::MorrisExtrapolation)
    pair_mask_ |= kMorrisNoSlip;
  no_slip_extrapolation_ = (pair_mask_ & kMorrisNoSlip) != 0;
  if (spec_.artificial_viscosity) pair_mask_ |= kArtificialViscosity;
  if (spec_.xsph && spec_.xsph->epsilon > 0) pair_mask_ |= kXsph;
  if (spec_.density_diffusion) {
    if (!(pair_mask_ & kContinuity))
      throw CaseError("/physics/density_diffusion", "density diffusion needs the continuity density");
    pair_mask_ |= kDensityDiffusion;
  }

  need_strain_ = (pair_mask_ & kViscStress) != 0;
  compile_rheology();  // before the lookup: a rheology selects the harmonic pair viscosity
  if ((pair_mask_ & kViscMorris) && spec_.viscosity_harmonic_mean.value_or(rheology_.has_value()))
    pair_mask_ |= kHarmonicMean;
  // The implicit solve takes the Morris term (and its wall and pair-viscosity variants)
  // out of the pair loop; a case with no viscosity has nothing to solve and builds none.
  const bool implicit = spec_.viscosity_solver && spec_.viscosity_solver->method == ViscositySolver::Implicit;
  if (implicit && (pair_mask_ & kViscStress))
    throw CaseError("/numerics/viscosity_solver/method",
                    "the implicit viscosity solver discretises the Morris et al. 1997 term: it needs "
                    "physics.viscosity.form 'morris'");
  if (implicit && (pair_mask_ & kViscMorris)) {
    implicit_mask_ = pair_mask_ & (kViscMorris | kMorrisNoSlip | kHarmonicMean);
    pair_mask_ &= ~implicit_mask_;
    implicit_.emplace();
    implicit_clock_.emplace("viscosity.implicit");
    implicit_ctx_.particles = &P_;
    implicit_ctx_.grid = &grid_;
    implicit_ctx_.fluid = &fluid_;
    implicit_ctx_.kernel = spec_.kernel;
    implicit_ctx_.h = h_;
    implicit_ctx_.eta2 = std::pow(spec_.viscosity_eta_factor * h_, 2);
    implicit_ctx_.harmonic_mean = (implicit_mask_ & kHarmonicMean) != 0;
    implicit_ctx_.no_slip_extrapolation = no_slip_extrapolation_;
    implicit_ctx_.beta_max = spec_.walls.morris_beta_max;
    implicit_ctx_.tolerance = spec_.viscosity_solver->tolerance;
    implicit_ctx_.max_iterations = spec_.viscosity_solver->max_iterations;
  }
  pair_fn_ = find_pair_forces<D>(spec_.kernel, pair_mask_);
  if (need_strain_) {
    P_.strain_rate.assign(P_.size(), Mat<D>::Zero());
    P_.shear_rate.assign(P_.size(), 0.0);
    strain_.emplace("strain_rate");
    reorder_by_cell();  // fills strained_
  }
  if (need_history_) {
    P_.strain.assign(P_.size(), Mat<D>::Zero());
    strain_history_.emplace("rheology.strain_history");
  }
  if (spec_.density == DensityMethod::Summation) summation_.emplace("density.summation");
  compile_wall_treatment();

  pair_ctx_.particles = &P_;
  pair_ctx_.clusters = spec_.cluster_pair_loop;
  pair_ctx_.grid = &grid_;
  pair_ctx_.fluid = &fluid_;
  pair_ctx_.h = h_;
  pair_ctx_.support = support_;
  pair_ctx_.gravity = to_vec<D>(spec_.gravity);
  if (spec_.base_shaking) {
    shaking_.emplace("body_force.base_shaking[" + shaking_form_name(*spec_.base_shaking) + "]");
    shaking_dt_cap_ = shaking_step_cap(*spec_.base_shaking);  // a(t) is sampled once a step
  }
  if (spec_.artificial_viscosity) {
    pair_ctx_.av_alpha = spec_.artificial_viscosity->alpha;
    pair_ctx_.av_beta = spec_.artificial_viscosity->beta;
    const double phi = spec_.artificial_viscosity->phi_factor * h_;
    pair_ctx_.av_phi2 = phi * phi;
  }
  if (spec_.xsph) pair_ctx_.xsph_epsilon = spec_.xsph->epsilon, pair_ctx_.xsph_over_walls = spec_.xsph->over_walls;
  if ((pair_mask_ & kXsph) && spec_.xsph->form == XsphForm::Velocity) {
    xsph_velocity_.emplace("xsph.velocity");
    xsph_drift_ = 0.0;
  }
  pair_ctx_.beta_max = spec_.walls.morris_beta_max;
  pair_ctx_.eta2 = std::pow(spec_.viscosity_eta_factor * h_, 2);
  if (spec_.density_diffusion) {
    pair_ctx_.ddt_2delta_h = 2.0 * spec_.density_diffusion->delta * h_;
    // the start's g / M (core/scene/hydrostatic.hpp), so that psi vanishes on its lattice
    pair_ctx_.ddt_gravity = balanced_gravity();
    // Without a vertical gravity the hydrostatic part is zero and Fourtakas's psi is
    // Molteni's exactly (rho^H_j|i = rho_i): skip the EOS inversion (a pow per pair).
    pair_ctx_.ddt_fourtakas = spec_.density_diffusion->form == DensityDiffusionForm::Fourtakas &&
                              pair_ctx_.ddt_gravity.squaredNorm() > 0;
  }
  if (spec_.shifting) {
    shifting_.emplace("particle_shifting");
    shift_ctx_.particles = &P_;
    shift_ctx_.grid = &grid_;
    shift_ctx_.fluid = &fluid_;
    shift_ctx_.kernel = spec_.kernel;
    shift_ctx_.h = h_;
    shift_ctx_.dx = dx_;
    shift_ctx_.spec = *spec_.shifting;
  }

  pre_ctx_.particles = &P_;
  pre_ctx_.grid = &grid_;
  pre_ctx_.fluid = &fluid_;
  pre_ctx_.strained = &strained_;
  pre_ctx_.kernel = spec_.kernel;
  pre_ctx_.h = h_;
  pre_ctx_.wall_extrapolation = no_slip_extrapolation_;
  pre_ctx_.walls_strained = !no_slip_extrapolation_;
  pre_ctx_.clusters = spec_.cluster_pair_loop;  // numerics.pair_loop, as the pair loop's  // as index_slots fills strained_
  pre_ctx_.beta_max = spec_.walls.morris_beta_max;
  // The lists' skin, where a cluster loop may run and the grid leaves room for its wider
  // block (ClusterPairs::fits with kSub + 1 cells: a periodic x of 9 cells or more). At most
  // half the support: the block reaches kSub + 1 cells of half a support.
  if (spec_.cluster_pair_loop && spec_.pair_list_skin > 0 && kernel_has_lanes(spec_.kernel) &&
      ClusterPairs<D>::fits(grid_, CellGrid<D>::kSub + 1)) {
    list_skin_ = std::min(spec_.pair_list_skin, 0.5) * support_ * h_;
    P_.x_list.assign(P_.size(), Vec<D>::Zero());
  }

  if (walls_) {
    if (spec_.walls.lennard_jones) {
      lj_ = spec_.walls.lennard_jones;
      lj_->cutoff = lennard_jones_cutoff(spec_.walls, dx_);
      wall_clock_.emplace("walls.lennard_jones");
    } else {
      wall_clock_.emplace("walls.crossing_monitor");
    }
    // The pass looks max(r0, 1.5 dx) around each fluid particle for the wall particles, which
    // are SPH particles at the same places when the walls interact: inside the support, the
    // pair loop knows which fluid particles have one (issue 15: the pass was a second
    // neighbour search over all the fluid every step).
    const double reach = std::max(lj_ ? lj_->cutoff : 0.0, kWallPassReach * dx_);
    if (spec_.walls.sph_interaction && reach < support_ * h_) {
      near_wall_.assign(P_.size(), 0);
      pair_ctx_.near_wall = near_wall_.data();
    }
  }

  rheo_ctx_.particles = &P_;
  rheo_ctx_.fluid = &fluid_;

  apply_base_motion(time_);
  evaluate_forces();  // a^0, drho^0 for the first kick (and mu_eff at rest)
  // monitors at t = 0 feed the first adaptive time step
  for (auto i : fluid_) {
    monitors_.max_sound_speed = std::max(monitors_.max_sound_speed, P_.c0[i]);
    monitors_.max_kinematic_viscosity = std::max(monitors_.max_kinematic_viscosity, P_.mu[i] / P_.rho0[i]);
    monitors_.max_acceleration = std::max(monitors_.max_acceleration, P_.a[i].norm());
    monitors_.max_speed = std::max(monitors_.max_speed, P_.v[i].norm());
  }
  if (!rheology_ && !fluid_.empty()) {  // constant viscosities: report their range once
    visc_range_.min = visc_range_.max = P_.mu[fluid_[0]];
    for (auto i : fluid_) {
      visc_range_.min = std::min(visc_range_.min, P_.mu[i]);
      visc_range_.max = std::max(visc_range_.max, P_.mu[i]);
    }
  }
}

// The rheology layer: a model per material that names a non-Newtonian law, and the
// strain-rate / strain-history modules that the laws or the requested outputs need.
template <int D>
void Simulation<D>::compile_rheology() {
  std::string names;
  bool yield = false;
  viscosity_cap_ = 0.0;
  rheo_ctx_.water_table = spec_.water_table;
  rheo_ctx_.gravity_y = spec_.gravity[1];
  for (const auto& m : spec_.materials) {
    const bool active = m.rheology && m.rheology->model != "newtonian";
    models_.push_back(active ? rheology::make_model(m) : nullptr);
    rheo_ctx_.by_material.push_back(models_.back().get());
    viscosity_cap_ = std::max(viscosity_cap_, active ? models_.back()->viscosity_cap() : m.dynamic_viscosity);
    if (!active) continue;
    need_strain_ = true;
    need_history_ = need_history_ || models_.back()->needs_strain();
    yield = yield || models_.back()->has_yield_stress();
    const std::string d = models_.back()->describe();
    if (names.find(d) == std::string::npos) names += (names.empty() ? "" : "+") + d;
  }
  if (!names.empty()) rheology_.emplace("rheology." + names);
  if (yield) P_.yield_stress.assign(P_.size(), 0.0);

  // Outputs that ask for gamma-dot or strain switch their module on (and only then).
  std::vector<std::string> requested = spec_.output.snapshot_fields;
  for (const auto& probe : spec_.probes) requested.insert(requested.end(), probe.fields.begin(), probe.fields.end());
  for (const auto& name : requested) {
    const FieldInfo* info = find_field(name);
    if (!info) continue;
    if (info->needs == FieldNeeds::StrainRate) need_strain_ = true;
    if (info->needs == FieldNeeds::StrainHistory) need_strain_ = need_history_ = true;
  }
}

template <int D>
bool Simulation<D>::computes_field(const std::string& name) const {
  const FieldInfo* info = find_field(name);
  if (!info) return false;
  switch (info->needs) {
    case FieldNeeds::Nothing: return true;
    case FieldNeeds::StrainRate: return need_strain_;
    case FieldNeeds::StrainHistory: return need_history_;
  }
  return false;
}

template <int D>
std::vector<std::string> Simulation<D>::default_snapshot_fields() const {
  std::vector<std::string> out;
  for (const auto& f : available_fields()) {
    const std::string name(f.name);
    if (!computes_field(name)) continue;
    // rheology outputs are noise in a Newtonian run's snapshots
    if (!rheology_ && (name == "yield_stress" || name == "yielded" || name == "effective_viscosity")) continue;
    out.push_back(name);
  }
  return out;
}

template <int D>
std::vector<std::string> Simulation<D>::module_names() const {
  std::vector<std::string> names;
  for (const auto& t : module_timings()) names.push_back(t.name);
  return names;
}

template <int D>
std::vector<ModuleTiming> Simulation<D>::module_timings() const {
  std::vector<ModuleTiming> out{kick_drift_.timing(), neighbours_.timing()};
  if (summation_) out.push_back(summation_->timing());
  if (wall_velocity_) out.push_back(wall_velocity_->timing());
  if (strain_) out.push_back(strain_->timing());
  out.push_back(eos_.timing());
  if (rheology_) out.push_back(rheology_->timing());
  if (wall_pressure_) out.push_back(wall_pressure_->timing());
  if (shaking_) out.push_back(shaking_->timing());
  ModuleTiming pair = pair_.timing();
  std::string terms;
  for (const auto& t : pair_term_names(pair_mask_)) terms += (terms.empty() ? "" : ",") + t;
  if (to_vec<D>(spec_.gravity).squaredNorm() > 0 || shaking_) terms += ",body_force";
  pair.name += "[" + terms + "]";
  out.push_back(pair);
  if (wall_clock_) out.push_back(wall_clock_->timing());
  out.push_back(kick_.timing());
  if (implicit_clock_) {
    ModuleTiming t = implicit_clock_->timing();
    const auto terms = pair_term_names(implicit_mask_);  // {"pressure", "viscosity.morris..."}
    t.name += "[" + terms.back().substr(std::string("viscosity.").size()) + ",cg.jacobi]";
    out.push_back(t);
  }
  if (strain_history_) out.push_back(strain_history_->timing());
  if (xsph_velocity_) out.push_back(xsph_velocity_->timing());
  if (shifting_) out.push_back(shifting_->timing());
  out.push_back(monitor_clock_.timing());
  return out;
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace liqsph
