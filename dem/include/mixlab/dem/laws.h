#pragma once
// Contact laws of the PFC2D 3.1 contact-bond model (docs/design.md "DEM contact-bond model"), each
// a small evaluator with a Params struct and one evaluate(). A contact model composes three slots
// at compile time,
//   ContactModel<NormalLaw, ShearLaw, BondLaw>,
// and the engine's loop over contacts (written once, in simulation.cpp) calls only
// ContactModel::evaluate. A parallel bond or a displacement-softening bond is a further BondLaw
// with its own State; the loop does not change.
//
// Conventions (SI): n is the unit normal from disk i to disk j (or from the wall to the disk), t =
// (-n_y, n_x). overlap = r_i + r_j - distance (m), positive when the disks interpenetrate.
// Fn > 0 is compression (pushes j along +n); Fs is the shear force on j along +t (the force on i
// is the opposite). dus = relative tangential displacement of j's contact point with respect to
// i's during the step (m). Every evaluate() is symmetric in the two disks: swapping them flips n,
// t and dus together, so Fn and Fs come out bit-identical.
//
// Energy bookkeeping (docs/dem.md "Energy"): a contact stores the energy of its springs,
// Fn^2/(2 Kn) + Fs^2/(2 Ks). Central differences give the disks exactly the trapezoid-rule work
// 1/2 (f_old + f_new) * (displacement over the step), so the energy a step takes out of a spring is
//   D = 1/2 (f_old + f_new) * delta - (f_new^2 - f_old^2) / (2 k),
// zero while the spring stays on its elastic branch. For the shear spring, delta = -dus and
// f_new = f_trial - cut, which simplifies to D = (f_trial - f_new)(f_old + f_new)/(2 k). For the
// normal spring D is non-zero only on a kink: a bond breaking, an unbonded contact opening or
// closing within the step (then delta is the overlap change). With this D the engine's energy
// balance closes to round-off for linear springs.
//
// Stiffness: each spring law gives its stiffness k (N/m, stiffness(Params)), and ContactModel
// derives from them what the rest of the engine needs, so that no other code restates the law:
// the spring energy above, and the stiffness a contact gives a disk for the critical time step
// (time_step.h): translational max(Kn, Ks) (N/m), rotational Ks r^2 (N m).
#include <algorithm>
#include <cmath>

#include "mixlab/dem/types.h"

namespace mixlab::dem::laws {

/// What the engine measures about a contact in one step.
struct Kinematics {
  double overlap;         // m, this step
  double overlap_old;     // m, as stored at the previous evaluation (gives the old force)
  double overlap_change;  // m, overlap(n) - overlap(n-1) from the positions of both steps
  double dus;             // m, tangential displacement increment of j relative to i
};

/// Energy removed by a cut from f_trial to f_new (see the header comment). J.
inline double cut_energy(double f_trial, double f_new, double f_old, double k) {
  return (f_trial - f_new) * (f_old + f_new) / (2.0 * k);
}

/// Linear normal spring: Fn = Kn * overlap (PFC2D linear contact model; Kn is the series value
/// Kn = knA*knB/(knA+knB)). Tension (overlap < 0) is returned as is; whether it is allowed is the
/// bond law's business.
struct LinearNormal {
  struct Params {
    double kn;  // N/m, series normal stiffness
  };
  struct Result {
    double fn;  // N, compression positive
  };
  static Result evaluate(const Params& p, double overlap) { return {p.kn * overlap}; }
  static double stiffness(const Params& p) { return p.kn; }  // N/m
};

/// Incremental linear shear spring with Coulomb slip: Fs_trial = Fs_old - Ks * dus; an unbonded
/// contact slips so that |Fs| <= mu * max(Fn, 0) (exactly mu*Fn at the slip limit).
struct CoulombShear {
  struct Params {
    double ks;  // N/m, series shear stiffness
    double mu;  // friction coefficient (-)
  };
  struct Result {
    double fs;     // N
    bool slipped;  // the Coulomb limit cut the trial force
  };
  static double trial(const Params& p, double fs_old, double dus) { return fs_old - p.ks * dus; }
  static double stiffness(const Params& p) { return p.ks; }  // N/m
  /// The slip rule for an unbonded contact whose normal force is `fn` (already clamped >= 0).
  static Result evaluate(const Params& p, double fs_trial, double fn) {
    const double limit = p.mu * fn;
    if (std::abs(fs_trial) > limit) return {std::copysign(limit, fs_trial), true};
    return {fs_trial, false};
  }
};

/// PFC2D contact bond (point glue, no moment): while intact it allows tension and no slip; it
/// breaks in tension when -Fn >= n_bond and in shear when |Fs| >= s_bond (strengths are forces,
/// N). The tension test comes first, as in PFC2D. After either break the contact is unbonded and
/// the ordinary rules (no tension, Coulomb slip) apply from the same step.
struct ContactBond {
  struct State {
    double n_strength;  // N
    double s_strength;  // N
  };
  static BondOutcome evaluate(const State& s, double fn, double fs) {
    if (-fn >= s.n_strength) return BondOutcome::broken_tension;
    if (std::abs(fs) >= s.s_strength) return BondOutcome::broken_shear;
    return BondOutcome::intact;
  }
};

/// The composite law the engine evaluates for every contact.
template <class Normal, class Shear, class Bond>
struct ContactModel {
  using NormalLaw = Normal;
  using ShearLaw = Shear;
  using BondLaw = Bond;
  struct Params {
    typename Normal::Params normal;
    typename Shear::Params shear;
  };
  struct Result {
    double fn;          // N, compression positive
    double fs;          // N, on j along +t
    double energy;      // J, stored in the contact's springs after the step
    double dissipated;  // J, taken out by slip or by the clamp of an open contact
    double released;    // J, taken out by a bond breaking this step
    bool slipped;
    BondOutcome broken;  // intact unless the bond broke this step
  };

  /// Energy stored in the contact's springs (J): Fn^2/(2 Kn) + Fs^2/(2 Ks), fn and fs in N (see
  /// the header comment). The one formula of the engine's energy bookkeeping.
  static double spring_energy(const Params& p, double fn, double fs) {
    return fn * fn / (2.0 * Normal::stiffness(p.normal)) +
           fs * fs / (2.0 * Shear::stiffness(p.shear));
  }

  /// The translational stiffness the contact gives each of its disks for the critical time step
  /// (N/m): max(Kn, Ks) (time_step.h).
  static double translational_stiffness(const Params& p) {
    return std::max(Normal::stiffness(p.normal), Shear::stiffness(p.shear));
  }

  /// The rotational stiffness the contact gives a disk of radius r (m) for the critical time step
  /// (N m): Ks r^2 (time_step.h); r = 1 gives it divided by r^2.
  static double rotational_stiffness(const Params& p, double r) {
    return Shear::stiffness(p.shear) * r * r;
  }

  /// Force of an unbonded or bonded contact from its stored overlap (for fn_old and snapshots).
  static double stored_normal(const Params& p, double overlap, bool bonded) {
    const double fn = Normal::evaluate(p.normal, overlap).fn;
    return (bonded || fn > 0.0) ? fn : 0.0;
  }

  static Result evaluate(const Params& p, const typename Bond::State& bond, bool bonded,
                         double fs_old, const Kinematics& k) {
    Result r{};
    const double fn_trial = Normal::evaluate(p.normal, k.overlap).fn;
    const double fs_trial = Shear::trial(p.shear, fs_old, k.dus);
    const double fn_old = stored_normal(p, k.overlap_old, bonded);
    r.broken = BondOutcome::intact;
    bool still_bonded = bonded;
    if (bonded) {
      r.broken = Bond::evaluate(bond, fn_trial, fs_trial);
      still_bonded = r.broken == BondOutcome::intact;
    }
    if (still_bonded) {
      r.fn = fn_trial;
      r.fs = fs_trial;
    } else {
      r.fn = fn_trial > 0.0 ? fn_trial : 0.0;
      const auto s = Shear::evaluate(p.shear, fs_trial, r.fn);
      r.fs = s.fs;
      r.slipped = s.slipped;
      const bool kink = r.broken != BondOutcome::intact || ((fn_trial > 0.0) != (fn_old > 0.0));
      const double normal_cut =
          kink ? 0.5 * (fn_old + r.fn) * k.overlap_change -
                     (r.fn * r.fn - fn_old * fn_old) / (2.0 * Normal::stiffness(p.normal))
               : 0.0;
      const double cut = normal_cut + cut_energy(fs_trial, r.fs, fs_old, Shear::stiffness(p.shear));
      if (r.broken != BondOutcome::intact)
        r.released = cut;
      else
        r.dissipated = cut;
    }
    r.energy = spring_energy(p, r.fn, r.fs);
    return r;
  }
};

/// The PFC2D 3.1 contact-bond model of the seed: linear springs, Coulomb slip, contact bond.
using PfcContactBondModel = ContactModel<LinearNormal, CoulombShear, ContactBond>;

}  // namespace mixlab::dem::laws
