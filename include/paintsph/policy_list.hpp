#pragma once
/// @file
/// policy_list<Ps...>: several step policies in one slot (a force slot holding a wind and surface tension, a
/// diffusion slot holding two laws). apply() runs each enabled part in order, max_dt() is the smallest of their
/// limits, settings hold each part's settings, and state() saves each part's state.
///
///   using bundle = policies<>::with_surface_tension<policy_list<my_wind, surface_tension::akinci>>;
///   builder.surface_tension({{wind_settings, akinci_settings}});

#include <algorithm>
#include <tuple>
#include <utility>
#include <vector>

#include "paintsph/config.hpp"
#include "paintsph/core/materials.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/policies.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// Step policies applied one after the other in one slot (see the file comment). Each part is default
/// constructible, copyable and has a settings_type and settings (configurable_policy).
template <configurable_policy... Ps>
class policy_list {
 public:
  /// True when any part is enabled (a list of disabled parts costs nothing).
  static constexpr bool enabled = (Ps::enabled || ...);

  /// Each part's settings, in the order of Ps.
  struct settings_type {
    std::tuple<typename Ps::settings_type...> parts;  ///< the settings of part k: std::get<k>(parts)

    /// Calls each part's validate(), when it has one (config_error names the part's field).
    void validate() const {
      std::apply([](const auto&... s) { (validate_one(s), ...); }, parts);
    }

   private:
    template <class S>
    static void validate_one(const S& s) {
      if constexpr (requires { s.validate(); }) s.validate();
    }
  };
  settings_type settings;  ///< set through the builder's slot setter

  /// Part k (its settings are copied in from `settings` at each apply() and max_dt() call).
  template <std::size_t K>
  [[nodiscard]] auto& part() noexcept {
    return std::get<K>(parts_);
  }
  /// Part k, read-only.
  template <std::size_t K>
  [[nodiscard]] const auto& part() const noexcept {
    return std::get<K>(parts_);
  }

  /// Runs each enabled part's apply(ctx), in order.
  template <class Ctx>
  void apply(Ctx& ctx) {
    sync();
    std::apply([&](auto&... p) { (apply_one(p, ctx), ...); }, parts_);
  }

  /// The smallest of the enabled parts' limits, s.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const {
    sync();
    real dt = no_dt_limit;
    std::apply([&](const auto&... p) { ((dt = std::min(dt, max_dt_one(p, ctx))), ...); }, parts_);
    return dt;
  }

  /// The per-material parameters the parts declare (material_parameter_spec), in the order of Ps.
  static std::vector<material_parameter_spec> material_parameters() {
    std::vector<material_parameter_spec> specs;
    (detail::collect_material_parameters<Ps>(specs), ...);
    return specs;
  }

  /// Lets each part add its per-particle fields (the parts that have an add_fields() member).
  void add_fields(particle_set& fluid) {
    std::apply([&](auto&... p) { (add_fields_one(p, fluid), ...); }, parts_);
  }

  /// Saves or restores each part's state (the parts that have a state() member).
  template <class Archive>
  void state(Archive& a) {
    std::apply([&](auto&... p) { (state_one(p, a), ...); }, parts_);
  }

 private:
  // The builder sets `settings`; the parts read their own copy (the simulation calls max_dt() and apply() from
  // one thread).
  void sync() const {
    [&]<std::size_t... K>(std::index_sequence<K...>) { ((std::get<K>(parts_).settings = std::get<K>(settings.parts)), ...); }
    (std::index_sequence_for<Ps...>{});
  }
  template <class P, class Ctx>
  static void apply_one(P& p, Ctx& ctx) {
    if constexpr (P::enabled) p.apply(ctx);
  }
  template <class P, class Ctx>
  static real max_dt_one(const P& p, const Ctx& ctx) {
    if constexpr (P::enabled)
      return p.max_dt(ctx);
    else
      return no_dt_limit;
  }
  template <class P>
  static void add_fields_one(P& p, particle_set& fluid) {
    if constexpr (requires { p.add_fields(fluid); }) p.add_fields(fluid);
  }
  template <class P, class Archive>
  static void state_one(P& p, Archive& a) {
    if constexpr (requires { p.state(a); }) p.state(a);
  }

  mutable std::tuple<Ps...> parts_;
};

PAINTSPH_NAMESPACE_END
