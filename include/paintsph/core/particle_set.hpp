#pragma once
/// @file
/// particle_set: the per-particle state as a structure of arrays.
///
/// Every field is listed once, in for_each_field(). Reordering (cell or Morton sort), removal and
/// appending go through that list, so a field added there can never be forgotten by any of them.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// Symmetric 3x3 tensor stored as (xx, yy, zz, xy, xz, yz). Used for the elastic strain (dimensionless).
struct sym3 {
  real xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;  ///< components
  static constexpr bool state_packed = true;            ///< six reals, no padding: saved as its bytes

  /// The full matrix.
  [[nodiscard]] mat3 matrix() const noexcept {
    mat3 m;
    m << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    return m;
  }
  /// The symmetric part of m, (m + m^T) / 2.
  [[nodiscard]] static sym3 symmetric_part(const mat3& m) noexcept {
    return {m(0, 0), m(1, 1), m(2, 2), real(0.5) * (m(0, 1) + m(1, 0)), real(0.5) * (m(0, 2) + m(2, 0)), real(0.5) * (m(1, 2) + m(2, 1))};
  }
};

static_assert(sizeof(sym3) == 6 * sizeof(real));

/// Stable particle identifier: survives reordering and removal, never reused within one set.
using particle_id = std::uint32_t;

/// Structure-of-arrays particle storage.
///
/// Following particles. The simulation permutes the arrays (every settings.reorder_interval sub-steps, into cell
/// order) and removes particles (absorption, remove_outside), so an index is valid only until the next advance().
/// A renderer or a game that follows particles keeps their ids (ids(), never reused) and looks each one up with
/// find(id), O(1) through a table by id that add(), reorder() and remove_if() keep current.
///
/// Sizes: every field holds size() entries, except concentration(), which holds size() * pigment_count()
/// (particle-major: the K pigments of particle i are at [i*K, i*K+K)).
/// Spans returned by the accessors are valid until the next call that changes size() or reorders.
class particle_set {
 public:
  /// Creates an empty set whose particles carry `pigments` concentrations each.
  explicit particle_set(std::size_t pigments = 0) : pigments_(pigments) {}

  /// Number of particles.
  [[nodiscard]] std::size_t size() const noexcept { return position_.size(); }
  /// True when there are no particles.
  [[nodiscard]] bool empty() const noexcept { return position_.empty(); }
  /// Number of pigment concentrations per particle (K).
  [[nodiscard]] std::size_t pigment_count() const noexcept { return pigments_; }

  /// Appends one particle with zero velocity, density, pressure, strain and concentrations; returns its index.
  std::size_t add(const vec3& position, real mass, std::uint16_t material);
  /// Reserves capacity for n particles in every field.
  void reserve(std::size_t n);

  /// Applies a permutation: new particle k is old particle order[k]. `order` must be a permutation of
  /// [0, size()); every field moves. Allocates a new array per field; see the overload with scratch.
  void reorder(std::span<const std::uint32_t> order);
  /// As reorder(order), permuting each field into the same field of `scratch` and swapping the two, so that
  /// nothing is allocated when scratch's fields already have the capacity (a scratch set kept between calls:
  /// after the first call it holds the previous arrays). Its contents are left unspecified. Must not be *this.
  void reorder(std::span<const std::uint32_t> order, particle_set& scratch);
  /// Removes the particles whose flag is non-zero (keeps the survivors' relative order); returns how many.
  std::size_t remove_if(std::span<const std::uint8_t> remove);
  /// Index of the particle with the given id, or size() when it is not present (removed, or never added). O(1).
  [[nodiscard]] std::size_t find(particle_id id) const noexcept { return id < index_.size() && index_[id] != absent ? index_[id] : size(); }
  /// Ids handed out so far (the next add() gets this id), so every id is < id_count(); the id table holds
  /// 4 bytes per id ever handed out.
  [[nodiscard]] particle_id id_count() const noexcept { return next_id_; }

  /// Positions, m.
  [[nodiscard]] std::span<vec3> positions() noexcept { return position_; }
  [[nodiscard]] std::span<const vec3> positions() const noexcept { return position_; }  ///< read-only view
  /// Velocities, m/s.
  [[nodiscard]] std::span<vec3> velocities() noexcept { return velocity_; }
  [[nodiscard]] std::span<const vec3> velocities() const noexcept { return velocity_; }  ///< read-only view
  /// Masses, kg.
  [[nodiscard]] std::span<real> masses() noexcept { return mass_; }
  [[nodiscard]] std::span<const real> masses() const noexcept { return mass_; }  ///< read-only view
  /// Densities, kg/m^3 (computed each sub-step).
  [[nodiscard]] std::span<real> densities() noexcept { return density_; }
  [[nodiscard]] std::span<const real> densities() const noexcept { return density_; }  ///< read-only view
  /// Pressures, Pa (computed each sub-step; >= 0).
  [[nodiscard]] std::span<real> pressures() noexcept { return pressure_; }
  [[nodiscard]] std::span<const real> pressures() const noexcept { return pressure_; }  ///< read-only view
  /// Material index into the simulation's fluid materials.
  [[nodiscard]] std::span<std::uint16_t> materials() noexcept { return material_; }
  [[nodiscard]] std::span<const std::uint16_t> materials() const noexcept { return material_; }  ///< read-only view
  /// Stable ids.
  [[nodiscard]] std::span<const particle_id> ids() const noexcept { return id_; }
  /// Pigment concentrations, dimensionless mass fractions in [0, 1], K per particle (particle-major).
  [[nodiscard]] std::span<real> concentrations() noexcept { return concentration_; }
  [[nodiscard]] std::span<const real> concentrations() const noexcept { return concentration_; }  ///< read-only view
  /// The K concentrations of particle i.
  [[nodiscard]] std::span<real> concentration(std::size_t i) noexcept {
    return std::span<real>(concentration_).subspan(i * pigments_, pigments_);
  }
  [[nodiscard]] std::span<const real> concentration(std::size_t i) const noexcept {  ///< read-only view
    return std::span<const real>(concentration_).subspan(i * pigments_, pigments_);
  }
  /// Elastic strain tensors, dimensionless.
  [[nodiscard]] std::span<sym3> strains() noexcept { return strain_; }
  [[nodiscard]] std::span<const sym3> strains() const noexcept { return strain_; }  ///< read-only view
  /// Lucas-Washburn front l of the paper under the particle, m: a copy of the paper's state (absorption::
  /// paper_sheet), written by absorption::lucas_washburn while the particle stands on absorbing paper; 0 before.
  [[nodiscard]] std::span<real> penetrations() noexcept { return penetration_; }
  [[nodiscard]] std::span<const real> penetrations() const noexcept { return penetration_; }  ///< read-only view
  /// Liquid volume the paper has already drawn from this particle (absorption::lucas_washburn removes the
  /// particle when this reaches its absorbable volume), m^3.
  [[nodiscard]] std::span<real> absorbed_volumes() noexcept { return absorbed_; }
  [[nodiscard]] std::span<const real> absorbed_volumes() const noexcept { return absorbed_; }  ///< read-only view

  /// Adds a per-particle field of `components` reals per particle (a policy's own state: a warm start, a
  /// compensation term), zero for every particle; it is reordered, removed, emitted, checkpointed and hashed with
  /// the built-in fields. Returns its handle for field(). Adding a name that exists with the same number of
  /// components returns the existing handle (a policy may add its fields again); throws config_error
  /// ("particle_set.add_field") for a built-in name, an existing name with another count, an empty name or a
  /// count outside [1, 64].
  std::size_t add_field(std::string_view name, std::size_t components = 1);
  /// Handle of the added field `name`, or no_field.
  [[nodiscard]] std::size_t find_field(std::string_view name) const noexcept;
  /// Number of added fields (handles are 0 .. added_field_count() - 1).
  [[nodiscard]] std::size_t added_field_count() const noexcept { return added_.size(); }
  /// Values of an added field: size() * components reals, particle-major (handle from add_field()).
  [[nodiscard]] std::span<real> field(std::size_t handle) noexcept { return added_[handle].values; }
  /// Read-only view of an added field.
  [[nodiscard]] std::span<const real> field(std::size_t handle) const noexcept { return added_[handle].values; }
  /// What find_field() returns for a name that was not added.
  static constexpr std::size_t no_field = static_cast<std::size_t>(-1);

  /// Lists the set's state for state_writer and state_reader (core/state_archive.hpp): the pigment count, the id
  /// counter and table, the added fields' names and sizes, and every field. A set restored from data with other
  /// added fields than its own throws config_error ("checkpoint.particle_fields").
  template <class Archive>
  void state(Archive& a) {
    a(pigments_, next_id_, index_);
    const std::string own = added_names();
    std::vector<char> names(own.begin(), own.end());
    a(names);
    if (!std::equal(names.begin(), names.end(), own.begin(), own.end())) throw_fields_mismatch(std::string(names.begin(), names.end()));
    fields_of(
        pigments_, [&](std::string_view, std::size_t, auto& v) { a(v); }, *this);
  }
  /// True when every field holds size() entries (concentrations size() * pigment_count()), every id is below
  /// id_count() and the id table matches the ids: what restore_state() checks after reading a set.
  [[nodiscard]] bool consistent() const noexcept;

  /// Calls f(name, vector, components_per_particle) for every per-particle field: the one registry.
  template <class F>
  void for_each_field(F&& f) {
    fields_of(
        pigments_, [&](std::string_view name, std::size_t stride, auto& v) { f(name, v, stride); }, *this);
  }

 private:
  // The registry: f(name, components_per_particle, field of s...) for every per-particle field, the same field
  // of each set in `s` side by side (k = pigment count, the concentration stride).
  template <class F, class... S>
  static void fields_of(std::size_t k, F&& f, S&... s) {
    f(std::string_view("position"), std::size_t{1}, s.position_...);
    f(std::string_view("velocity"), std::size_t{1}, s.velocity_...);
    f(std::string_view("mass"), std::size_t{1}, s.mass_...);
    f(std::string_view("density"), std::size_t{1}, s.density_...);
    f(std::string_view("pressure"), std::size_t{1}, s.pressure_...);
    f(std::string_view("material"), std::size_t{1}, s.material_...);
    f(std::string_view("id"), std::size_t{1}, s.id_...);
    f(std::string_view("concentration"), k, s.concentration_...);
    f(std::string_view("strain"), std::size_t{1}, s.strain_...);
    f(std::string_view("penetration"), std::size_t{1}, s.penetration_...);
    f(std::string_view("absorbed_volume"), std::size_t{1}, s.absorbed_...);
    const auto& first = std::get<0>(std::tie(s...));  // every set in `s` holds the same added fields
    for (std::size_t e = 0; e < first.added_.size(); ++e)
      f(std::string_view(first.added_[e].name), first.added_[e].components, s.added_[e].values...);
  }

  // A field a policy added: name, components per particle, values.
  struct added_field {
    std::string name;
    std::size_t components = 1;
    std::vector<real> values;
  };
  // "name:components;..." of the added fields, as saved in a checkpoint.
  [[nodiscard]] std::string added_names() const;
  [[noreturn]] void throw_fields_mismatch(const std::string& saved) const;

  static constexpr std::uint32_t absent = UINT32_MAX;  // index_ of an id that is not present
  std::size_t pigments_ = 0;
  particle_id next_id_ = 0;
  std::vector<std::uint32_t> index_;  // index of each id handed out, or absent; not a per-particle field
  std::vector<vec3> position_, velocity_;
  std::vector<real> mass_, density_, pressure_;
  std::vector<std::uint16_t> material_;
  std::vector<particle_id> id_;
  std::vector<real> concentration_;
  std::vector<sym3> strain_;
  std::vector<real> penetration_, absorbed_;
  std::vector<added_field> added_;
};

PAINTSPH_NAMESPACE_END
