#pragma once
// Base shaking (issue 13 §2): the container's acceleration history a(t), applied as the
// equivalent non-inertial body force. The case frame is the container's: a rigid container
// accelerating by a(t) is the same problem as a container at rest under the body force
// g - a(t) (the d'Alembert force of a translating frame; Faltinsen & Timokha 2009, Sloshing,
// ch. 2). We choose the body force over moving wall particles because
//   - walls stay fixed, so their cell grid is built once and the crossing monitor keeps
//     its static geometry;
//   - velocities, displacements and probes come out relative to the container, which is
//     what a shaking-table test measures (displacement of the ground against the box);
//   - the extrapolated wall pressure of Adami, Hu & Adams 2012 (eq. 27) takes g - a_w for
//     an accelerating wall, and reads the same body force (core/boundary/adami.cpp).
// Not covered: a container that rotates or deforms (a body force cannot stand for it).
//
// Two forms:
//   sinusoid  a(t) = A w(t') sin(2 pi f t' + phase), t' = t - start in [0, duration], with
//             w a half-cosine taper over `ramp` seconds at both ends (a Tukey window),
//             which starts and ends the motion without a jump in acceleration;
//   record    samples (t_k, a_k) from a strong-motion record, linear between samples, zero
//             before the first and after the last (shifted by `start`, scaled by `scale`).
// Outside the motion a(t) = 0: the body force is plain gravity.
#include <array>
#include <string>
#include <vector>

namespace liqsph {

using ShakePoint = std::array<double, 3>;  // m/s^2, the unused components 0 (as case Points)

struct SinusoidShaking {
  ShakePoint amplitude{};  // A, m/s^2, a vector in the case frame
  double frequency = 1.0;  // f, Hz
  double duration = 1.0;   // s
  double ramp = 0.0;       // taper length at each end, s (<= duration / 2)
  double phase = 0.0;      // rad
};

struct RecordShaking {
  std::vector<double> time;             // s, strictly increasing
  std::vector<ShakePoint> acceleration;  // m/s^2, after any unit conversion and scale
};

struct BaseShakingSpec {
  enum class Form { Sinusoid, Record } form = Form::Sinusoid;
  double start = 0.0;  // s: the motion begins at t = start
  SinusoidShaking sinusoid;
  RecordShaking record;
};

// a(t) in m/s^2 (3 components; the unused ones 0).
ShakePoint base_acceleration(const BaseShakingSpec& s, double t);

// The last time at which a(t) can be nonzero, s.
double shaking_end_time(const BaseShakingSpec& s);

// The shortest time scale the motion carries: 1/f, or the smallest sample interval of a
// record.
double shaking_time_scale(const BaseShakingSpec& s);

// The longest step that resolves the motion, s: 40 steps a period of a sinusoid (the
// kick-drift-kick phase error (w dt)^2 / 24 stays below 0.1 %), and two per sample interval
// of a record, so that no sample is stepped over. The adaptive step is capped there; a fixed
// step longer than it is refused.
double shaking_step_cap(const BaseShakingSpec& s);

// "sinusoid" or "record": the module's name in the pipeline.
std::string shaking_form_name(const BaseShakingSpec& s);

}  // namespace liqsph
