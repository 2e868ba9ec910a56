// SPDX-License-Identifier: Apache-2.0
// The one configuration check (model/require.hpp) and the enum-name tables (model/enum_names.hpp).
#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/enum_names.hpp"
#include "model/require.hpp"

namespace hfpc {
namespace {

std::string message_of(const auto& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Require, PassesSilentlyAndNamesScopeFieldValueAndRangeOtherwise) {
  constexpr Require require{"sim::WorldConfig"};
  EXPECT_NO_THROW(require(true, "gravity", "finite"));
  EXPECT_NO_THROW(require(true, "gravity", "finite", 1.0));
  EXPECT_EQ(message_of([&] { require(false, "physics_timestep_s", "in (0, 0.01] s", -0.5); }),
            "sim::WorldConfig: physics_timestep_s = -0.5 is invalid; allowed: in (0, 0.01] s");
  EXPECT_EQ(message_of([&] { require(false, "k_p", ">= 0 for every DoF"); }),
            "sim::WorldConfig: k_p is invalid; allowed: >= 0 for every DoF");
  constexpr Require faults{"sim::WorldConfig", "faults."};
  EXPECT_EQ(message_of([&] { faults(false, "skip_cycle_probability", "in [0, 1]", 1.5); }),
            "sim::WorldConfig: faults.skip_cycle_probability = 1.5 is invalid; allowed: in [0, 1]");
}

TEST(Bound, ClosedAndOpenEndsAndNonFiniteValues) {
  constexpr Bound closed{.lo = 1e-4, .hi = 0.002, .unit = "s"};
  static_assert(closed.contains(1e-4) && closed.contains(0.002) && !closed.contains(0.00201));
  constexpr Bound open{.lo = 0.0, .hi = 1.0, .lo_open = true, .hi_open = true};
  static_assert(!open.contains(0.0) && !open.contains(1.0) && open.contains(0.5));
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr Bound everything{.lo = -kInf, .hi = kInf};
  EXPECT_FALSE(everything.contains(kInf));
  EXPECT_FALSE(everything.contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(everything.contains(-1e300));
  EXPECT_EQ(closed.text(), "[0.0001, 0.002] s");
  EXPECT_EQ(open.text(), "(0, 1)");
}

TEST(Require, ABoundNamesItsOwnRangeAndUnit) {
  constexpr Require require{"sim::WorldConfig", "pad."};
  constexpr Bound mass{.lo = 0.001, .hi = 0.1, .hi_open = true, .unit = "kg"};
  EXPECT_NO_THROW(require(mass, "mass_kg", 0.001));
  EXPECT_EQ(message_of([&] { require(mass, "mass_kg", 0.1); }),
            "sim::WorldConfig: pad.mass_kg = 0.1 is invalid; allowed: [0.001, 0.1) kg");
}

enum class Colour { red, green, blue };
constexpr std::array<EnumName<Colour>, 3> kColourNames{
    {{Colour::red, "red"}, {Colour::green, "green"}, {Colour::blue, "blue"}}};

TEST(EnumNames, EveryNameRoundTripsAndAnUnknownOneListsTheAllowedNames) {
  for (const auto& entry : kColourNames) {
    EXPECT_STREQ(enum_name(kColourNames, entry.value), entry.name);
    EXPECT_EQ(enum_from_name(kColourNames, entry.name, "Paint", "colour"), entry.value);
  }
  EXPECT_STREQ(enum_name(kColourNames, static_cast<Colour>(7)), "unknown");
  EXPECT_STREQ(enum_name(kColourNames, static_cast<Colour>(7), "red"), "red");
  EXPECT_EQ(enum_names(kColourNames), "red, green, blue");
  EXPECT_EQ(message_of([] { enum_from_name(kColourNames, "mauve", "Paint", "colour"); }),
            "Paint: colour = \"mauve\" is invalid; allowed: red, green, blue");
}

}  // namespace
}  // namespace hfpc
