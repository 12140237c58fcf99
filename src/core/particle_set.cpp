#include "paintsph/core/particle_set.hpp"

#include <algorithm>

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
