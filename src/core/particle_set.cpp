#include "paintsph/core/particle_set.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "paintsph/core/error.hpp"

PAINTSPH_NAMESPACE_BEGIN

std::size_t particle_set::add(const vec3& position, real mass, std::uint16_t material) {
  const std::size_t i = size();
  for_each_field([](std::string_view, auto& v, std::size_t stride) { v.resize(v.size() + stride); });
  position_[i] = position;
  velocity_[i] = vec3::Zero();
  mass_[i] = mass;
  material_[i] = material;
  id_[i] = next_id_++;
  index_.push_back(static_cast<std::uint32_t>(i));
  return i;
}

void particle_set::reserve(std::size_t n) {
  for_each_field([n](std::string_view, auto& v, std::size_t stride) { v.reserve(n * stride); });
  if (n > size()) index_.reserve(index_.size() + (n - size()));
}

void particle_set::reorder(std::span<const std::uint32_t> order) {
  particle_set scratch(pigments_);
  reorder(order, scratch);
}

void particle_set::reorder(std::span<const std::uint32_t> order, particle_set& scratch) {
  PAINTSPH_ASSERT(order.size() == size());
  PAINTSPH_ASSERT(&scratch != this);
  // The scratch set gets the same added fields (their values are overwritten below).
  if (scratch.added_.size() != added_.size()) scratch.added_.resize(added_.size());
  for (std::size_t e = 0; e < added_.size(); ++e) {
    scratch.added_[e].name = added_[e].name;
    scratch.added_[e].components = added_[e].components;
  }
  scratch.pigments_ = pigments_;
  fields_of(
      pigments_,
      [order](std::string_view, std::size_t stride, auto& v, auto& out) {
        out.resize(v.size());
        for (std::size_t k = 0; k < order.size(); ++k) {
          std::copy_n(v.begin() + static_cast<std::ptrdiff_t>(order[k] * stride), stride,
                      out.begin() + static_cast<std::ptrdiff_t>(k * stride));
        }
        v.swap(out);
      },
      *this, scratch);
  for (std::size_t k = 0; k < id_.size(); ++k) index_[id_[k]] = static_cast<std::uint32_t>(k);
}

std::size_t particle_set::remove_if(std::span<const std::uint8_t> remove) {
  PAINTSPH_ASSERT(remove.size() == size());
  const std::size_t n = size();
  std::size_t removed = 0;
  for (std::size_t i = 0, w = 0; i < n; ++i) index_[id_[i]] = remove[i] != 0 ? absent : static_cast<std::uint32_t>(w++);
  for_each_field([&](std::string_view, auto& v, std::size_t stride) {
    std::size_t w = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (remove[i] != 0) continue;
      if (w != i)
        std::copy_n(v.begin() + static_cast<std::ptrdiff_t>(i * stride), stride, v.begin() + static_cast<std::ptrdiff_t>(w * stride));
      ++w;
    }
    v.resize(w * stride);
    removed = n - w;
  });
  return removed;
}

std::size_t particle_set::add_field(std::string_view name, std::size_t components) {
  const std::string label = fmt::format("\"{}\" with {} components", name, components);
  if (name.empty() || components < 1 || components > 64)
    throw config_error("particle_set.add_field", label, "a non-empty name and 1 to 64 components");
  bool builtin = false;
  for_each_field([&](std::string_view n, auto&, std::size_t) { builtin = builtin || n == name; });
  const std::size_t existing = find_field(name);
  if (existing != no_field) {
    if (added_[existing].components == components) return existing;
    throw config_error("particle_set.add_field", label,
                       fmt::format("{} components, as the field was added with", added_[existing].components));
  }
  if (builtin) throw config_error("particle_set.add_field", label, "a name that is not a built-in field");
  added_.push_back({std::string(name), components, std::vector<real>(size() * components, real(0))});
  return added_.size() - 1;
}

std::size_t particle_set::find_field(std::string_view name) const noexcept {
  for (std::size_t e = 0; e < added_.size(); ++e)
    if (added_[e].name == name) return e;
  return no_field;
}

std::string particle_set::added_names() const {
  std::string s;
  for (const added_field& f : added_) s += fmt::format("{}:{};", f.name, f.components);
  return s;
}

void particle_set::throw_fields_mismatch(const std::string& saved) const {
  throw config_error("checkpoint.particle_fields", saved.empty() ? "none" : saved,
                     fmt::format("the fields this simulation's policies add: {}", added_names().empty() ? "none" : added_names()));
}

bool particle_set::consistent() const noexcept {
  const std::size_t n = size();
  bool sizes = true;
  fields_of(
      pigments_, [&](std::string_view, std::size_t stride, const auto& v) { sizes = sizes && v.size() == n * stride; }, *this);
  if (!sizes || index_.size() != next_id_) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (id_[i] >= next_id_ || index_[id_[i]] != i) return false;
  std::size_t present = 0;
  for (const std::uint32_t k : index_) present += k != absent ? 1 : 0;
  return present == n;
}

PAINTSPH_NAMESPACE_END
