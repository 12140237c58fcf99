#include <catch2/catch.hpp>

#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include "paintsph/core/state_hash.hpp"
#include "paintsph/simulation.hpp"
#include "scenes/scenes.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {
std::uint64_t hash_text(const std::string& s) {
  ps::fnv1a_64 h;
  h.bytes(s.data(), s.size());
  return h.value();
}

std::uint64_t hash_of(const ps::particle_set& p) {
  ps::fnv1a_64 h;
  ps::hash_append(h, p);
  return h.value();
}

// A set whose every field holds distinct non-zero values.
ps::particle_set filled_set(std::size_t n) {
  ps::particle_set p(2);
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<real>(i);
    p.add(vec3(r, 2 * r, 3 * r), 1 + r, static_cast<std::uint16_t>(i % 3));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<real>(i) + real(0.5);
    p.velocities()[i] = vec3(-r, r, real(0.25) * r);
    p.densities()[i] = 1000 + r;
    p.pressures()[i] = 10 * r;
    p.concentration(i)[0] = real(0.01) * r;
    p.concentration(i)[1] = real(0.02) * r;
    p.strains()[i] = ps::sym3{r, 2 * r, 3 * r, 4 * r, 5 * r, 6 * r};
    p.penetrations()[i] = real(1e-6) * r;
    p.absorbed_volumes()[i] = real(1e-9) * r;
  }
  return p;
}

// Changes one value of a field, whatever its type (a new field type must be added here).
void bump(real& v) { v += 1; }
void bump(vec3& v) { v.x() += 1; }
void bump(ps::sym3& s) { s.yz += 1; }
void bump(std::uint16_t& v) { v = static_cast<std::uint16_t>(v + 7); }
void bump(std::uint32_t& v) { v += 1000; }
}  // namespace

TEST_CASE("fnv1a_64 matches the published test vectors", "[state_hash]") {
  CHECK(hash_text("") == 0xcbf29ce484222325ULL);
  CHECK(hash_text("a") == 0xaf63dc4c8601ec8cULL);
  CHECK(hash_text("foobar") == 0x85944171f73967e8ULL);
  // Integers go in least significant byte first: 0x61 ('a') as one byte hashes like "a".
  ps::fnv1a_64 h;
  h.integer(0x61, 1);
  CHECK(h.value() == 0xaf63dc4c8601ec8cULL);
}

TEST_CASE("state hash of a particle set ignores the order and sees every field", "[state_hash]") {
  const ps::particle_set base = filled_set(40);
  const std::uint64_t h0 = hash_of(base);
  CHECK(hash_of(filled_set(40)) == h0);

  // Any permutation (the simulation's cell-order sort) leaves the hash unchanged.
  ps::particle_set shuffled = base;
  std::vector<std::uint32_t> order(shuffled.size());
  std::iota(order.begin(), order.end(), std::uint32_t{0});
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>((i * 17 + 5) % order.size());  // 17 coprime to 40
  shuffled.reorder(order);
  CHECK(shuffled.positions()[0] != base.positions()[0]);
  CHECK(hash_of(shuffled) == h0);

  // One changed value in any registered field changes it.
  std::vector<std::string> names;
  ps::particle_set probe = base;
  probe.for_each_field([&](std::string_view name, auto&, std::size_t) { names.emplace_back(name); });
  REQUIRE(names.size() >= 11);
  for (std::size_t f = 0; f < names.size(); ++f) {
    ps::particle_set changed = base;
    std::size_t field = 0;
    changed.for_each_field([&](std::string_view, auto& values, std::size_t per) {
      if (field++ == f) bump(values[7 * per]);
    });
    INFO("field " << names[f]);
    CHECK(hash_of(changed) != h0);
  }

  // Removing a particle changes it.
  ps::particle_set fewer = base;
  std::vector<std::uint8_t> remove(fewer.size(), 0);
  remove[3] = 1;
  fewer.remove_if(remove);
  CHECK(hash_of(fewer) != h0);
}

TEST_CASE("state hash of a hydrostatic column is the same for 1 and 2 threads", "[state_hash][threads]") {
  ps::scenes::hydrostatic_column scene;
  scene.spacing = real(0.02);
  auto run = [&](int threads, int frames) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    ps::simulation_builder<> b;
    auto sim = scene.configure(b).build();
    for (int f = 0; f < frames; ++f) (void)sim.advance(real(1) / 60);
    return ps::state_hash(sim);
  };
  const std::uint64_t one = run(1, 6), two = run(2, 6), longer = run(2, 7);
  INFO(fmt::format("1 thread {:#018x}, 2 threads {:#018x}, one frame more {:#018x}", one, two, longer));
  CHECK(one == two);
  CHECK(longer != two);
}
