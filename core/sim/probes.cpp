#include "core/sim/probes.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"
#include "core/fields.hpp"
#include "core/kernels/kernels.hpp"
#include "core/sim/cancel.hpp"
#include "core/sim/probe_types.hpp"

namespace liqsph {

template <int D>
void particle_field_value(const ParticleSet<D>& P, std::uint32_t i, const std::string& name,
                          std::vector<double>& out) {
  auto vec = [&](const Vec<D>& v) { for (int d = 0; d < D; ++d) out.push_back(v[d]); };
  if (name == "position") vec(P.x[i]);
  else if (name == "velocity") vec(P.v[i]);
  else if (name == "displacement") vec(P.disp[i]);
  else if (name == "acceleration") vec(P.a[i]);
  else if (name == "density") out.push_back(P.rho[i]);
  else if (name == "pressure") out.push_back(P.p[i]);
  else if (name == "mass") out.push_back(P.m[i]);
  else if (name == "kind") out.push_back(static_cast<double>(P.kind[i]));
  else if (name == "id") out.push_back(static_cast<double>(P.id[i]));
  else if (name == "effective_viscosity") out.push_back(P.mu[i]);
  else if (name == "yield_stress") out.push_back(P.yield_stress.empty() ? 0.0 : P.yield_stress[i]);
  else if (name == "shear_rate" || name == "shear_stress" || name == "yielded") {
    const double gd = P.shear_rate.empty() ? 0.0 : P.shear_rate[i];
    const double tau = P.mu[i] * gd;
    const double tau_y = P.yield_stress.empty() ? 0.0 : P.yield_stress[i];
    out.push_back(name == "shear_rate" ? gd : name == "shear_stress" ? tau : (tau >= tau_y ? 1.0 : 0.0));
  } else if (name.rfind("strain_", 0) == 0 && !P.strain.empty()) {
    const auto& e = P.strain[i];
    if (name == "strain_xx") out.push_back(e(0, 0));
    else if (name == "strain_yy") out.push_back(e(1, 1));
    else if (name == "strain_xy") out.push_back(e(0, 1));
    else out.push_back(std::sqrt(0.5 * e.squaredNorm()));
  }
  else throw CaseError("", "field '" + name + "' is not computed by this engine");
}

std::vector<ProbeQuantity> probe_quantities(const ProbeSpec& ps, int dimension) {
  static const char* axes[] = {"_x", "_y", "_z"};
  std::vector<ProbeQuantity> out;
  auto field_info = [&](const std::string& f) {
    const FieldInfo* info = find_field(f);
    if (!info) throw CaseError(ps.json_pointer + "/fields", "unknown field '" + f + "'");
    return info;
  };
  switch (ps.kind) {
    case ProbeKind::Particle:
      for (const auto& f : ps.fields) {
        const FieldInfo* info = field_info(f);
        out.push_back({f, std::string(info->unit), info->vector ? dimension : 1});
      }
      break;
    case ProbeKind::Line: {
      const params::Values v = params::resolve(probe_type(ps.kind).parameters, ps.parameters, ps.json_pointer);
      const int n = static_cast<int>(v["samples"]);
      for (const auto& f : ps.fields) {
        const FieldInfo* info = field_info(f);
        if (info->vector)
          for (int d = 0; d < dimension; ++d) out.push_back({f + axes[d], std::string(info->unit), n});
        else
          out.push_back({f, std::string(info->unit), n});
      }
      out.push_back({"support", "1", n});
      break;
    }
    case ProbeKind::SurgeFront: out.push_back({"front_x", "m", 1}); break;
    case ProbeKind::ColumnHeight: out.push_back({"height", "m", 1}); break;
    case ProbeKind::Force: out.push_back({"force", dimension == 2 ? "N/m" : "N", dimension}); break;
  }
  return out;
}

template <int D>
ProbeRecorder<D>::ProbeRecorder(const CaseSpec& spec, const Simulation<D>& sim) : dx_(spec.spacing) {
  const auto& P = sim.particles();
  for (const auto& ps : spec.probes) {
    poll_cancel();  // a particle probe scans every fluid particle
    ProbeLayout layout;
    layout.name = ps.name;
    layout.quantities = probe_quantities(ps, D);
    Tracked t;
    t.kind = ps.kind;
    t.fields = ps.fields;
    // the type's numeric members, defaults filled (core/sim/probe_types.cpp)
    const params::Values v = params::resolve(probe_type(ps.kind).parameters, ps.parameters, ps.json_pointer);
    switch (ps.kind) {
      case ProbeKind::Particle: {
        layout.kind = "particle";
        Vec<D> target;
        for (int d = 0; d < D; ++d) target[d] = ps.position[d];
        double best = std::numeric_limits<double>::infinity();
        for (auto i : sim.fluid_slots()) {
          const double r2 = (P.x[i] - target).squaredNorm();
          if (r2 < best) { best = r2; t.particle_id = P.id[i]; }
        }
        const auto slot = sim.slot_of(t.particle_id);
        for (int d = 0; d < 3; ++d) layout.coordinates.push_back(d < D ? P.x[slot][d] : 0.0);
        break;
      }
      case ProbeKind::Line: {
        layout.kind = "line";
        const int n = static_cast<int>(v["samples"]);  // >= 2 (its block)
        for (int s = 0; s < n; ++s) {
          if ((s & 4095) == 4095) poll_cancel();
          Vec<D> p;
          for (int d = 0; d < D; ++d) p[d] = ps.from[d] + (ps.to[d] - ps.from[d]) * s / (n - 1);
          t.points.push_back(p);
          for (int d = 0; d < 3; ++d) layout.coordinates.push_back(d < D ? p[d] : 0.0);
        }
        break;
      }
      case ProbeKind::SurgeFront:
        layout.kind = "surge_front";
        break;
      case ProbeKind::ColumnHeight:
        layout.kind = "column_height";
        t.strip_lo = v["wall_x"];
        t.strip_hi = v["wall_x"] + (v["strip_width"] > 0 ? v["strip_width"] : 2.0 * dx_);
        break;
      case ProbeKind::Force:
        layout.kind = "force";
        t.body = ps.body_index;
        break;
    }
    layouts_.push_back(std::move(layout));
    tracked_.push_back(std::move(t));
  }
}

template <int D>
void ProbeRecorder<D>::sample(Simulation<D>& sim, std::vector<ProbeSample>& out) const {
  const auto& P = sim.particles();
  for (std::size_t k = 0; k < tracked_.size(); ++k) {
    poll_cancel();
    const Tracked& t = tracked_[k];
    ProbeSample s;
    s.probe = k;
    s.time = sim.time();
    switch (t.kind) {
      case ProbeKind::Particle: {
        const auto slot = sim.slot_of(t.particle_id);
        for (const auto& f : t.fields) particle_field_value(P, slot, f, s.values);
        break;
      }
      case ProbeKind::Line: {
        const double h = sim.smoothing_length();
        const std::size_t n = t.points.size();
        std::vector<std::vector<double>> sums(n);
        std::vector<double> support(n, 0.0);
        kernels::with_kernel<D>(sim.spec().kernel, [&](auto kernel) {
          using K = decltype(kernel);
          const double radius2 = std::pow(K::support() * h, 2);
          std::vector<double> value;
          for (std::size_t s_i = 0; s_i < n; ++s_i) {
            if ((s_i & 1023) == 1023) poll_cancel();
            sim.grid().for_each_neighbour(t.points[s_i], radius2, P.x,
                                          [&](std::uint32_t j, const Vec<D>&, double r2) {
              if (P.kind[j] != ParticleKind::Fluid) return;
              const double w = P.m[j] / P.rho[j] * K::w(std::sqrt(r2) / h, h);
              support[s_i] += w;
              value.clear();
              for (const auto& f : t.fields) particle_field_value(P, j, f, value);
              if (sums[s_i].empty()) sums[s_i].assign(value.size(), 0.0);
              for (std::size_t q = 0; q < value.size(); ++q) sums[s_i][q] += w * value[q];
            });
          }
        });
        // layout order: quantity-major (all samples of quantity 0, then quantity 1, ...)
        std::size_t width = 0;
        for (const auto& f : t.fields) width += find_field(f)->vector ? D : 1;
        for (std::size_t q = 0; q < width; ++q)
          for (std::size_t s_i = 0; s_i < n; ++s_i)
            s.values.push_back(support[s_i] > 0 && !sums[s_i].empty() ? sums[s_i][q] / support[s_i] : 0.0);
        for (std::size_t s_i = 0; s_i < n; ++s_i) s.values.push_back(support[s_i]);
        break;
      }
      case ProbeKind::SurgeFront: {
        double front = -std::numeric_limits<double>::infinity();
        for (auto i : sim.fluid_slots()) front = std::max(front, P.x[i][0]);
        s.values.push_back(front + 0.5 * dx_);
        break;
      }
      case ProbeKind::ColumnHeight: {
        double top = -std::numeric_limits<double>::infinity();
        for (auto i : sim.fluid_slots())
          if (P.x[i][0] >= t.strip_lo && P.x[i][0] <= t.strip_hi) top = std::max(top, P.x[i][D - 1]);
        s.values.push_back(std::isfinite(top) ? top + 0.5 * dx_ : 0.0);
        break;
      }
      case ProbeKind::Force: {
        const Vec<D> f = sim.wall_body_force(t.body);
        for (int d = 0; d < D; ++d) s.values.push_back(f[d]);
        break;
      }
    }
    out.push_back(std::move(s));
  }
}

template <int D>
std::vector<std::int32_t> ProbeRecorder<D>::tracked_ids() const {
  std::vector<std::int32_t> ids;
  for (const auto& t : tracked_) ids.push_back(t.particle_id);
  return ids;
}

template <int D>
void ProbeRecorder<D>::set_tracked_ids(const std::vector<std::int32_t>& ids) {
  if (ids.size() != tracked_.size())
    throw std::invalid_argument("probe state for " + std::to_string(ids.size()) + " probes, the case has " +
                                std::to_string(tracked_.size()));
  for (std::size_t k = 0; k < ids.size(); ++k) tracked_[k].particle_id = ids[k];
}

template class ProbeRecorder<2>;
template class ProbeRecorder<3>;
template void particle_field_value<2>(const ParticleSet<2>&, std::uint32_t, const std::string&, std::vector<double>&);
template void particle_field_value<3>(const ParticleSet<3>&, std::uint32_t, const std::string&, std::vector<double>&);

}  // namespace liqsph
