#pragma once
// Small enums shared by the DEM engine's public API, each with one to_string / parse pair.
// Strings appear only at the edges (CLI, files); inside the engine everything is an enum.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace mixlab::dem {

/// Phase of a disk (docs/design.md "DEM contact-bond model"): aggregate or matrix (binder + fines).
/// Void pixels make no disk, so there is no void phase here.
enum class Phase : std::uint8_t { aggregate = 0, matrix = 1 };

/// Contact type; the per-type parameter table (ContactTable) is indexed by it.
///   aggregate_aggregate (AA): inside a grain or between touching grains
///   matrix_matrix       (MM)
///   aggregate_matrix    (AM): the interface
///   aggregate_wall, matrix_wall: a disk against a wall (the "ball-wall" row, split by the disk's
///                       phase because the series stiffness depends on the ball's stiffness)
enum class ContactType : std::uint8_t {
  aggregate_aggregate = 0,
  matrix_matrix = 1,
  aggregate_matrix = 2,
  aggregate_wall = 3,
  matrix_wall = 4,
};
inline constexpr std::size_t contact_type_count = 5;
inline constexpr std::array<ContactType, contact_type_count> all_contact_types{
    ContactType::aggregate_aggregate, ContactType::matrix_matrix, ContactType::aggregate_matrix,
    ContactType::aggregate_wall, ContactType::matrix_wall};

/// The ball-ball type of two phases (symmetric in its arguments).
constexpr ContactType ball_ball_type(Phase a, Phase b) {
  if (a != b) return ContactType::aggregate_matrix;
  return a == Phase::aggregate ? ContactType::aggregate_aggregate : ContactType::matrix_matrix;
}
/// The ball-wall type of a disk of phase `p`.
constexpr ContactType ball_wall_type(Phase p) {
  return p == Phase::aggregate ? ContactType::aggregate_wall : ContactType::matrix_wall;
}

/// How a disk moves: integrated from its forces, or with a prescribed velocity (fixed = zero).
enum class Fixity : std::uint8_t { free = 0, prescribed = 1 };

/// Which force of a bonded contact counts as its "maximum contact force" (docs/design.md "Maximum
/// contact force and Fbar").
///   tension_or_shear: max(max(-Fn, 0), |Fs|)   (default; the forces that can break a contact bond)
///   magnitude:        max(|Fn|, |Fs|)          (the seed-literal alternative)
///   failure_index:    max(-Fn/n_bond, |Fs|/s_bond) * (n_bond + s_bond)/2 (unequal strengths)
enum class MaxForceDefinition : std::uint8_t { tension_or_shear, magnitude, failure_index };

/// How a bond broke (or did not).
enum class BondOutcome : std::uint8_t { intact = 0, broken_tension = 1, broken_shear = 2 };

std::string_view to_string(Phase p);
std::string_view to_string(ContactType t);
std::string_view short_name(ContactType t);  // "AA", "MM", "AM", "AW", "MW"
std::string_view to_string(MaxForceDefinition d);
/// Parse functions throw DemInputError naming the text and the accepted values.
Phase parse_phase(std::string_view text);
ContactType parse_contact_type(std::string_view text);  // full name or short name
MaxForceDefinition parse_max_force_definition(std::string_view text);

}  // namespace mixlab::dem
