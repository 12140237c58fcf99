#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <set>

#include "paintsph/core/particle_set.hpp"

namespace ps = paintsph;
using ps::real;

namespace {
ps::particle_set make_set(std::size_t n, std::size_t pigments) {
  ps::particle_set s(pigments);
  for (std::size_t i = 0; i < n; ++i) {
    const real f = static_cast<real>(i);
    s.add(ps::vec3(f, 2 * f, 3 * f), real(0.5) + f, static_cast<std::uint16_t>(i % 3));
    s.velocities()[i] = ps::vec3(-f, 0, f);
    s.densities()[i] = 1000 + f;
    s.pressures()[i] = 10 * f;
    for (std::size_t k = 0; k < pigments; ++k) s.concentration(i)[k] = f + real(0.1) * static_cast<real>(k);
    s.strains()[i].xy = f;
    s.penetrations()[i] = real(1e-6) * f;
    s.absorbed_volumes()[i] = real(1e-9) * f;
  }
  return s;
}

// Checks that the particle with id `id` still carries every value make_set gave it.
void check_particle(const ps::particle_set& s, std::size_t i) {
  const ps::particle_id id = s.ids()[i];
  const real f = static_cast<real>(id);
  CHECK(s.positions()[i] == ps::vec3(f, 2 * f, 3 * f));
  CHECK(s.velocities()[i] == ps::vec3(-f, 0, f));
  CHECK(s.masses()[i] == real(0.5) + f);
  CHECK(s.densities()[i] == 1000 + f);
  CHECK(s.pressures()[i] == 10 * f);
  CHECK(s.materials()[i] == id % 3);
  for (std::size_t k = 0; k < s.pigment_count(); ++k) CHECK(s.concentration(i)[k] == f + real(0.1) * static_cast<real>(k));
  CHECK(s.strains()[i].xy == f);
  CHECK(s.penetrations()[i] == real(1e-6) * f);
  CHECK(s.absorbed_volumes()[i] == real(1e-9) * f);
}
}  // namespace

TEST_CASE("particle_set gives each particle a stable unique id", "[particle_set]") {
  auto s = make_set(100, 2);
  std::set<ps::particle_id> ids(s.ids().begin(), s.ids().end());
  CHECK(ids.size() == 100);
  CHECK(s.find(42) == 42);
  CHECK(s.find(1000) == s.size());
}

TEST_CASE("particle_set reorder moves every field", "[particle_set]") {
  auto s = make_set(57, 3);
  std::vector<std::uint32_t> order(s.size());
  std::iota(order.begin(), order.end(), 0u);
  // A fixed scramble: reverse, then rotate.
  std::reverse(order.begin(), order.end());
  std::rotate(order.begin(), order.begin() + 13, order.end());
  s.reorder(order);
  REQUIRE(s.size() == 57);
  for (std::size_t i = 0; i < s.size(); ++i) {
    CHECK(s.ids()[i] == order[i]);
    check_particle(s, i);
  }
}

TEST_CASE("particle_set removal drops the flagged particles from every field", "[particle_set]") {
  auto s = make_set(40, 2);
  std::vector<std::uint8_t> remove(s.size(), 0);
  for (std::size_t i = 0; i < s.size(); i += 3) remove[i] = 1;
  const std::size_t removed = s.remove_if(remove);
  CHECK(removed == 14);
  REQUIRE(s.size() == 26);
  CHECK(s.concentrations().size() == 26 * 2);
  for (std::size_t i = 0; i < s.size(); ++i) {
    CHECK(s.ids()[i] % 3 != 0);
    check_particle(s, i);
  }
  // New particles never reuse an id.
  const std::size_t k = s.add(ps::vec3::Zero(), 1, 0);
  CHECK(s.ids()[k] == 40);
}

TEST_CASE("particle_set registry lists every field with its stride", "[particle_set]") {
  auto s = make_set(5, 4);
  std::size_t fields = 0;
  s.for_each_field([&](std::string_view name, auto& v, std::size_t stride) {
    ++fields;
    INFO(name);
    CHECK(v.size() == s.size() * stride);
  });
  CHECK(fields == 11);
}

TEST_CASE("particle_set finds every id in O(1) through reorder, removal, appending and copies", "[particle_set][ids]") {
  auto s = make_set(300, 1);
  // Each check looks every id ever handed out up in the table and compares with a linear search.
  auto check_table = [](const ps::particle_set& p) {
    for (ps::particle_id id = 0; id < p.id_count() + 3; ++id) {
      const auto it = std::find(p.ids().begin(), p.ids().end(), id);
      CHECK(p.find(id) == static_cast<std::size_t>(it - p.ids().begin()));
    }
  };
  std::vector<std::uint32_t> order(s.size());
  std::iota(order.begin(), order.end(), 0u);
  std::reverse(order.begin(), order.end());
  std::rotate(order.begin(), order.begin() + 71, order.end());
  ps::particle_set scratch(1);
  s.reorder(order, scratch);
  check_table(s);
  std::vector<std::uint8_t> remove(s.size(), 0);
  for (std::size_t i = 0; i < s.size(); i += 4) remove[i] = 1;
  s.remove_if(remove);
  check_table(s);
  CHECK(s.find(s.ids()[10]) == 10);
  for (int k = 0; k < 5; ++k) s.add(ps::vec3::Zero(), 1, 0);
  CHECK(s.id_count() == 305);
  CHECK(s.find(304) == s.size() - 1);
  check_table(s);
  std::vector<std::uint32_t> back(s.size());
  std::iota(back.rbegin(), back.rend(), 0u);
  s.reorder(back);
  check_table(s);
  const ps::particle_set copy = s;
  check_table(copy);
}

TEST_CASE("particle_set: an added field follows its particles through adding, reordering, removal and copies", "[particle_set][fields]") {
  ps::particle_set s(0);
  for (int i = 0; i < 10; ++i) s.add(ps::vec3(static_cast<real>(i), 0, 0), 1, 0);
  const std::size_t tag = s.add_field("test.tag", 2);
  CHECK(s.add_field("test.tag", 2) == tag);  // adding again gives the same field
  CHECK(s.find_field("test.tag") == tag);
  CHECK(s.find_field("test.other") == ps::particle_set::no_field);
  CHECK(s.added_field_count() == 1);
  REQUIRE(s.field(tag).size() == 20);
  for (std::size_t i = 0; i < s.size(); ++i) {
    CHECK(s.field(tag)[2 * i] == 0);  // zero when added
    s.field(tag)[2 * i] = static_cast<real>(s.ids()[i]);
    s.field(tag)[2 * i + 1] = -static_cast<real>(s.ids()[i]);
  }
  auto follows = [&](const ps::particle_set& p) {
    REQUIRE(p.field(tag).size() == 2 * p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.ids()[i] >= 10) continue;  // added after the values were set
      CHECK(p.field(tag)[2 * i] == static_cast<real>(p.ids()[i]));
      CHECK(p.field(tag)[2 * i + 1] == -static_cast<real>(p.ids()[i]));
    }
  };
  std::vector<std::uint32_t> order(s.size());
  std::iota(order.rbegin(), order.rend(), 0u);
  ps::particle_set scratch(0);
  s.reorder(order, scratch);
  follows(s);
  std::vector<std::uint8_t> remove(s.size(), 0);
  remove[3] = remove[7] = 1;
  s.remove_if(remove);
  follows(s);
  const std::size_t fresh = s.add(ps::vec3::Zero(), 1, 0);
  CHECK(s.field(tag)[2 * fresh] == 0);
  CHECK(s.field(tag)[2 * fresh + 1] == 0);
  const ps::particle_set copy = s;
  follows(copy);
  CHECK(copy.consistent());
}

TEST_CASE("particle_set: add_field refuses built-in names, other sizes and bad counts", "[particle_set][fields]") {
  ps::particle_set s(1);
  s.add(ps::vec3::Zero(), 1, 0);
  CHECK_THROWS_WITH(s.add_field("velocity", 3), Catch::Contains("particle_set.add_field") && Catch::Contains("built-in"));
  CHECK_THROWS_WITH(s.add_field("", 1), Catch::Contains("non-empty"));
  CHECK_THROWS_WITH(s.add_field("x", 0), Catch::Contains("1 to 64"));
  CHECK_THROWS_WITH(s.add_field("x", 65), Catch::Contains("1 to 64"));
  (void)s.add_field("x", 3);
  CHECK_THROWS_WITH(s.add_field("x", 1), Catch::Contains("3 components"));
  CHECK(s.added_field_count() == 1);
}
