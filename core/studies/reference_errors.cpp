#include "core/studies/reference_errors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/scene/hydrostatic.hpp"
#include "core/studies/analytic_references.hpp"
#include "core/rheology/rheology.hpp"

namespace liqsph::studies {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Named {
  Reference ref;
  const char* name;
};
constexpr Named kNames[] = {
    {Reference::Poiseuille, "poiseuille"},       {Reference::Hydrostatic, "hydrostatic"},
    {Reference::MartinMoyce, "martin_moyce"},    {Reference::BinghamPoiseuille, "bingham_poiseuille"},
    {Reference::Couette, "couette"},             {Reference::InfiniteSlope, "infinite_slope"},
};

const FieldView* field(const SnapshotView& snap, const std::string& name) {
  for (const FieldView& f : snap.fields)
    if (f.name == name) return &f;
  return nullptr;
}

// The fluid bodies' boxes: [lo, hi] along axis d over all of them.
std::pair<double, double> fluid_extent(const CaseSpec& spec, int d) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const BodySpec& b : spec.bodies)
    if (b.kind == BodyKind::Fluid)
      if (const auto* box = std::get_if<BoxShape>(&b.shape)) lo = std::min(lo, box->min[d]), hi = std::max(hi, box->max[d]);
  return {lo, hi};
}

bool newtonian(const MaterialSpec& m) { return m.dynamic_viscosity > 0 && (!m.rheology || m.rheology->model == "newtonian"); }

// The first wall that moves along x: its speed and whether it lies above the fluid.
struct MovingWall {
  double speed = 0;
  bool above = true;
  bool found = false;
};
MovingWall moving_wall(const CaseSpec& spec) {
  const auto [y0, y1] = fluid_extent(spec, 1);
  for (const BodySpec& b : spec.bodies)
    if (b.kind == BodyKind::Wall && b.velocity[0] != 0)
      if (const auto* box = std::get_if<BoxShape>(&b.shape))
        return {b.velocity[0], 0.5 * (box->min[1] + box->max[1]) > 0.5 * (y0 + y1), true};
  return {};
}

// L_inf of the fluid's x velocity against u(y - y0), over `scale`.
template <class F>
double velocity_linf(const SnapshotView& snap, double y0, double scale, F&& u) {
  const FieldView* pos = field(snap, "position");
  const FieldView* kind = field(snap, "kind");
  const FieldView* vel = field(snap, "velocity");
  if (!pos || !kind || !vel || !(scale > 0)) return kNaN;
  double linf = 0;
  for (std::size_t i = 0; i < pos->count; ++i) {
    if (kind->data[i] != 0) continue;
    linf = std::max(linf, std::abs(vel->data[vel->components * i] - u(pos->data[pos->components * i + 1] - y0)));
  }
  return linf / scale;
}

double hydrostatic_error(const CaseSpec& spec, const SnapshotView& snap) {
  const FieldView* pos = field(snap, "position");
  const FieldView* kind = field(snap, "kind");
  const FieldView* p = field(snap, "pressure");
  const MaterialSpec& mat = spec.materials[0];
  const int D = spec.dimension;
  double g2 = 0;
  for (int d = 0; d < D; ++d) g2 += spec.gravity[d] * spec.gravity[d];
  const double g = std::sqrt(g2);
  if (!pos || !kind || !p || !(g > 0)) return kNaN;
  auto height = [&](const double* x) {  // along -g
    double s = 0;
    for (int d = 0; d < D; ++d) s -= spec.gravity[d] / g * x[d];
    return s;
  };
  // the fluid's initial top along -g, from its boxes' corners
  double top = -std::numeric_limits<double>::infinity();
  for (const BodySpec& b : spec.bodies)
    if (b.kind == BodyKind::Fluid)
      if (const auto* box = std::get_if<BoxShape>(&b.shape))
        for (int corner = 0; corner < (1 << D); ++corner) {
          double x[3];
          for (int d = 0; d < D; ++d) x[d] = (corner >> d & 1) ? box->max[d] : box->min[d];
          top = std::max(top, height(x));
        }
  double bottom = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pos->count; ++i)
    if (kind->data[i] == 0) bottom = std::min(bottom, height(&pos->data[pos->components * i]));
  const double H = top - bottom, B = mat.density * mat.sound_speed * mat.sound_speed / mat.gamma;
  const double deep = 3 * spec.spacing * spec.smoothing_ratio;
  double worst = 0;
  for (std::size_t i = 0; i < pos->count; ++i) {
    if (kind->data[i] != 0) continue;
    const double depth = top - height(&pos->data[pos->components * i]);
    if (depth < deep) continue;
    worst = std::max(worst, std::abs(p->data[i] - tait_hydrostatic_pressure(mat.density, B, mat.gamma, g, depth)));
  }
  return H > 0 ? worst / (mat.density * g * H) : kNaN;
}

}  // namespace

const char* reference_name(Reference r) {
  for (const Named& n : kNames)
    if (n.ref == r) return n.name;
  return "";
}

std::optional<Reference> reference_from_name(const std::string& name) {
  for (const Named& n : kNames)
    if (name == n.name) return n.ref;
  return std::nullopt;
}

std::string reference_description(Reference r) {
  switch (r) {
    case Reference::None: return "";
    case Reference::Poiseuille:
      return "L_inf of the x velocity against the Morris et al. (1997) start-up series, relative to the steady peak "
             "F L^2 / (8 nu)";
    case Reference::Hydrostatic:
      return "largest pressure error deeper than 3 h against the Tait hydrostatic profile, relative to rho0 g H";
    case Reference::MartinMoyce:
      return "RMS of the surge front X = x/H against Martin & Moyce (1952), the thesis's Tables 3.3-3.4, at the "
             "tabulated T = t sqrt(g/H) the run reaches (H the column height)";
    case Reference::BinghamPoiseuille:
      return "L_inf of the x velocity against the steady Bingham plane Poiseuille profile (Bird, Dai & Yarusso 1983), "
             "relative to its plug velocity";
    case Reference::Couette:
      return "L_inf of the x velocity against the Morris et al. (1997) Couette start-up series, relative to the wall "
             "speed V0";
    case Reference::InfiniteSlope:
      return "L_inf of the x velocity against the start-up of a Newtonian layer on an infinite slope (the exact "
             "series whose first mode is the thesis's eq. 2.2), relative to the steady surface velocity F H^2 / (2 nu)";
  }
  return "";
}

std::string reference_unavailable(Reference r, const CaseSpec& spec) {
  const std::string who = std::string("'") + reference_name(r) + "' ";
  if (spec.materials.empty()) return who + "needs a material";
  const MaterialSpec& m = spec.materials[0];
  const bool along_x = spec.gravity[0] != 0;
  switch (r) {
    case Reference::None:
    case Reference::Hydrostatic:
    case Reference::MartinMoyce: return "";  // checked elsewhere (a surge_front probe) or always available
    case Reference::Poiseuille:
      if (!(along_x && newtonian(m))) return who + "needs a flow driven along x (gravity[0] != 0) of a Newtonian viscous material";
      return "";
    case Reference::InfiniteSlope:
      if (!(along_x && newtonian(m))) return who + "needs a layer driven along x (gravity[0] != 0, the along-slope g sin(theta)) of a Newtonian viscous material";
      if (!spec.periodic[0]) return who + "needs a layer periodic along x (an infinite slope)";
      return "";
    case Reference::BinghamPoiseuille:
      if (!(along_x && m.rheology && m.rheology->model == "bingham" && rheology::initial_viscosity(m) > 0))
        return who + "needs a flow driven along x (gravity[0] != 0) of a Bingham material";
      if (m.rheology->yield_stress.ratio != 0) return who + "needs a constant yield stress (its ratio is not 0)";
      return "";
    case Reference::Couette:
      if (!newtonian(m)) return who + "needs a Newtonian viscous material";
      if (!moving_wall(spec).found) return who + "needs a box wall that moves along x (velocity[0] != 0)";
      if (spec.gravity[0] != 0) return who + "needs no driving force along x (gravity[0] = 0)";
      return "";
  }
  return "";
}

bool reference_uses_snapshot(Reference r) { return r != Reference::None && r != Reference::MartinMoyce; }

double snapshot_reference_error(Reference r, const CaseSpec& spec, const SnapshotView& snap) {
  if (spec.materials.empty() || !reference_unavailable(r, spec).empty()) return kNaN;
  const MaterialSpec& mat = spec.materials[0];
  const auto [y0, y1] = fluid_extent(spec, 1);
  const double F = spec.gravity[0], L = y1 - y0, t = snap.time;
  if (!(L > 0)) return kNaN;
  switch (r) {
    case Reference::Poiseuille: {
      const double nu = mat.dynamic_viscosity / mat.density;
      return velocity_linf(snap, y0, std::abs(F * L * L / (8 * nu)),
                           [&](double y) { return reference::poiseuille_velocity(y, t, F, nu, L); });
    }
    case Reference::InfiniteSlope: {
      const double nu = mat.dynamic_viscosity / mat.density;
      return velocity_linf(snap, y0, std::abs(F * L * L / (2 * nu)),
                           [&](double y) { return reference::infinite_slope_velocity(y, t, F, nu, L); });
    }
    case Reference::BinghamPoiseuille: {
      const RheologySpec& rh = *mat.rheology;
      const double tau = rh.yield_stress.constant, mu = rheology::initial_viscosity(mat);
      const double plug = reference::bingham_poiseuille_velocity(0.5 * L, F, mat.density, mu, tau, L);
      return velocity_linf(snap, y0, std::abs(plug), [&](double y) {
        return reference::bingham_poiseuille_velocity(y, F, mat.density, mu, tau, L);
      });
    }
    case Reference::Couette: {
      const MovingWall w = moving_wall(spec);
      const double nu = mat.dynamic_viscosity / mat.density;
      return velocity_linf(snap, y0, std::abs(w.speed), [&](double y) {
        return reference::couette_velocity(w.above ? y : L - y, t, w.speed, nu, L);
      });
    }
    case Reference::Hydrostatic: return hydrostatic_error(spec, snap);
    case Reference::None:
    case Reference::MartinMoyce: return kNaN;
  }
  return kNaN;
}

double martin_moyce_rms(const CaseSpec& spec, const std::vector<std::pair<double, double>>& front) {
  if (front.size() < 2) return kNaN;
  const int up = spec.dimension - 1;  // the column stands along the last axis, gravity -y (2D) or -z (3D)
  const double x0 = fluid_extent(spec, 0).first;
  const auto [b0, b1] = fluid_extent(spec, up);
  const double H = b1 - b0, g = std::abs(spec.gravity[up]);
  if (!(H > 0) || !(g > 0)) return kNaN;
  double sum = 0;
  int n = 0;
  for (const auto& row : reference::kMartinMoyce) {
    const double t = row.T / std::sqrt(g / H);
    if (t > front.back().first + 1e-12 || t < front.front().first) continue;
    std::size_t k = 1;
    while (k + 1 < front.size() && front[k].first < t) ++k;
    const auto [ta, xa] = front[k - 1];
    const auto [tb, xb] = front[k];
    const double x = tb > ta ? xa + (xb - xa) * (t - ta) / (tb - ta) : xb;
    const double X = (x - x0) / H;
    sum += (X - row.X_exp) * (X - row.X_exp);
    ++n;
  }
  return n ? std::sqrt(sum / n) : kNaN;
}

}  // namespace liqsph::studies
