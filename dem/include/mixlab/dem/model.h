#pragma once
// The DEM model as data: disks, bonds, walls, disk groups and the per-contact-type parameter table.
// A Model is plain data checked by validate(); a Simulation (simulation.h) copies it and steps it.
// Units are SI throughout: m, kg, N, s, rad. The model is 2D with an out-of-plane thickness t:
// a disk's mass is rho*pi*r^2*t and its moment of inertia m*r^2/2 (docs/design.md "Units and
// conventions").
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mixlab/dem/types.h"

namespace mixlab::dem {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

/// One row of the contact table: series stiffnesses and friction of a contact type, and the bond
/// strengths new bonds of this type get when the caller does not give per-bond strengths.
struct ContactParams {
  double kn = 0.0;           // N/m, series normal stiffness Kn = knA*knB/(knA+knB)
  double ks = 0.0;           // N/m, series shear stiffness
  double friction = 0.0;     // Coulomb coefficient mu (-)
  double bond_normal = 0.0;  // N, default contact-bond normal (tensile) strength
  double bond_shear = 0.0;   // N, default contact-bond shear strength
};

/// Per-contact-type parameters, indexed by ContactType.
class ContactTable {
 public:
  ContactParams& operator[](ContactType t) { return rows_[static_cast<std::size_t>(t)]; }
  const ContactParams& operator[](ContactType t) const {
    return rows_[static_cast<std::size_t>(t)];
  }

 private:
  std::array<ContactParams, contact_type_count> rows_{};
};

/// Series combination of two spring stiffnesses, k_a*k_b/(k_a+k_b) (PFC2D linear contact model).
double series_stiffness(double k_a, double k_b);

struct Disk {
  Vec2 position;        // m
  double radius = 0.0;  // m
  double mass = 0.0;    // kg (rho*pi*r^2*t)
  Phase phase = Phase::matrix;
  std::int32_t grain = -1;  // connected aggregate region id, -1 for matrix
  Fixity fixity = Fixity::free;
  Vec2 velocity;      // m/s: initial velocity, or the prescribed one
  double spin = 0.0;  // rad/s, initial angular velocity (prescribed disks do not rotate)
};

/// A contact bond between disks i and j (indices into Model::disks) with its own strengths, so
/// strengths can be drawn from a distribution per contact.
struct Bond {
  std::size_t i = 0;
  std::size_t j = 0;
  double n_strength = 0.0;  // N, tensile normal strength
  double s_strength = 0.0;  // N, shear strength
};

/// Servo control of a wall: each step the wall moves along `direction` (a unit vector pointing
/// into the specimen) with speed gain*(target - F), limited to max_speed, where F is the
/// compressive force the disks exert on the wall along -direction.
struct Servo {
  bool enabled = false;
  Vec2 direction{0.0, -1.0};
  double target_force = 0.0;  // N
  double gain = 0.0;          // (m/s)/N
  double max_speed = 0.0;     // m/s
};

/// A rigid wall that translates (no rotation): a line segment or a circular arc (e.g. an IDT
/// loading strip). Disks interact with its nearest point, from either side.
struct Wall {
  enum class Shape : std::uint8_t { segment, arc };
  Shape shape = Shape::segment;
  Vec2 a;                    // segment: first end point (m)
  Vec2 b;                    // segment: second end point (m)
  Vec2 centre;               // arc: centre (m)
  double radius = 0.0;       // arc: radius (m)
  double angle_begin = 0.0;  // arc: from this angle (rad, counter-clockwise from +x) ...
  double angle_end = 0.0;    // ... to this one; angle_end > angle_begin, span <= 2 pi
  Vec2 velocity;             // m/s, prescribed (ignored while the servo is enabled)
  Servo servo;
  double kn = 0.0;  // N/m, wall stiffness (in series with the ball's stiffness)
  double ks = 0.0;  // N/m
  std::string name;

  static Wall segment(Vec2 a, Vec2 b, std::string name = {});
  static Wall arc(Vec2 centre, double radius, double angle_begin, double angle_end,
                  std::string name = {});
};

/// A named set of disks whose summed reaction force and mean displacement are recorded (e.g. the
/// prescribed rows that load a lattice).
struct DiskGroup {
  std::string name;
  std::vector<std::size_t> disks;
};

/// Per-phase ball stiffness, kept so ball-wall contacts can put the ball in series with the wall.
struct BallStiffness {
  double kn = 0.0;  // N/m
  double ks = 0.0;  // N/m
};

struct Model {
  double thickness = 1.0;  // m, out-of-plane thickness t
  std::vector<Disk> disks;
  std::vector<Bond> bonds;
  std::vector<Wall> walls;
  std::vector<DiskGroup> groups;
  ContactTable contacts;  // AA, MM, AM rows: series values; wall rows: friction only (see below)
  std::array<BallStiffness, 2> ball{};  // indexed by Phase; ball-wall Kn = series(ball, wall)

  /// Adds a disk of density `rho` (kg/m^3): mass rho*pi*r^2*thickness. Returns its index.
  std::size_t add_disk(Vec2 position, double radius, double rho, Phase phase,
                       std::int32_t grain = -1);
  /// Adds a bond with the table's default strengths for the pair's contact type.
  void add_bond(std::size_t i, std::size_t j);
  void add_bond(std::size_t i, std::size_t j, double n_strength, double s_strength);
  /// The contact type of the pair (from the two phases).
  ContactType type_of(std::size_t i, std::size_t j) const;

  /// Throws DemInputError naming the offending item (e.g. "Model: disks[3].radius is -1, but must
  /// be > 0") for non-finite or non-positive radius, mass, thickness; negative stiffness or
  /// friction; zero stiffness for a used contact type; a bond to itself or out of range; a
  /// duplicated bond; a degenerate wall.
  void validate() const;
};

}  // namespace mixlab::dem
