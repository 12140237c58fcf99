#pragma once
/// @file
/// Growing reused storage without a heap allocation on every step: the scratch arrays of a step keep their
/// capacity between calls, and when a size creeps up (more neighbour pairs, more springs) the capacity at least
/// doubles, so the step allocates only O(log n) times over a run instead of at every new largest size.

#include <algorithm>
#include <cstddef>
#include <vector>

#include "paintsph/config.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// Makes room for n elements in v (elements, not bytes), never shrinking it: when n exceeds the capacity, the new
/// capacity is max(n + n / 4, 2 * capacity), so that a size that fluctuates by less than a quarter around its
/// first value never allocates again, and one that keeps growing allocates O(log n) times. The size and the
/// elements are unchanged. (std::vector::assign and resize allocate exactly n when they grow from a smaller
/// size, so a slowly growing size would allocate every time.)
template <class T, class A>
void reserve_growing(std::vector<T, A>& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(std::max(n + n / 4, 2 * v.capacity()));
}

PAINTSPH_NAMESPACE_END
