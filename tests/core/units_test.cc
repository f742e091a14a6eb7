// Unit parsing. Provenance: exact SI definitions (NIST SP 811) of the units.
#include "ambsynth/core/units.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace ambsynth {
namespace {

TEST(Units, LengthsAndPrefixes) {
  EXPECT_DOUBLE_EQ(ParseQuantityAs("2 mm", dim::Length()), 2e-3);
  EXPECT_DOUBLE_EQ(ParseQuantityAs("0.635 um", dim::Length()), 0.635e-6);
  EXPECT_DOUBLE_EQ(ParseQuantityAs("10 mil", dim::Length()), 254e-6);
  EXPECT_DOUBLE_EQ(ParseQuantityAs("1 in", dim::Length()), 0.0254);
  EXPECT_DOUBLE_EQ(ParseQuantityAs("3", dim::Length()), 3.0);  // bare number = SI
}

TEST(Units, CompoundUnits) {
  EXPECT_DOUBLE_EQ(ParseQuantityAs("7800 kg/m^3", dim::Density()), 7800.0);
  EXPECT_DOUBLE_EQ(ParseQuantityAs("7.8 g/cm^3", dim::Density()), 7800.0);
  EXPECT_DOUBLE_EQ(ParseQuantityAs("200 GPa", dim::Pressure()), 200e9);
  EXPECT_DOUBLE_EQ(ParseQuantityAs("100 N*s/m", dim::Damping()), 100.0);
  // The `002` seed's imperial values: 100 lbf/in = 17,513 N/m, -5000 lbf/in = -875,634.5 N/m.
  EXPECT_NEAR(ParseQuantityAs("100 lbf/in", dim::Stiffness()), 17512.68, 0.01);
  EXPECT_NEAR(ParseQuantityAs("-5000 lbf/in", dim::Stiffness()), -875634.0, 1.0);
  EXPECT_DOUBLE_EQ(ParseQuantityAs("1 kg*m^2", dim::Inertia()), 1.0);
  EXPECT_DOUBLE_EQ(ParseQuantityAs("3.8 mH", dim::Inductance()), 3.8e-3);
  EXPECT_DOUBLE_EQ(ParseQuantityAs("1.1 ohm", dim::Resistance()), 1.1);
  EXPECT_DOUBLE_EQ(ParseQuantityAs("1 cm^2", dim::Area()), 1e-4);
}

TEST(Units, SpeedsAreAngular) {
  EXPECT_NEAR(ParseQuantityAs("20000 rpm", dim::Frequency()), 2094.3951023931954, 1e-9);
  EXPECT_NEAR(ParseQuantityAs("50 Hz", dim::Frequency()), 314.15926535897932, 1e-12);
  EXPECT_DOUBLE_EQ(ParseQuantityAs("100 rad/s", dim::Frequency()), 100.0);
  EXPECT_NEAR(ParseQuantityAs("90 deg", dim::None()), 1.5707963267948966, 1e-15);
}

TEST(Units, Errors) {
  EXPECT_THROW(ParseQuantityAs("2 mmm", dim::Length()), std::invalid_argument);
  EXPECT_THROW(ParseQuantityAs("2 kg", dim::Length()), std::invalid_argument);
  EXPECT_THROW(ParseQuantityAs("abc", dim::Length()), std::invalid_argument);
  EXPECT_THROW(ParseQuantityAs("", dim::Length()), std::invalid_argument);
  EXPECT_THROW(ParseQuantityAs("2 m^", dim::Length()), std::invalid_argument);
  try {
    ParseQuantityAs("2 furlong", dim::Length());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("furlong"), std::string::npos);
  }
}

}  // namespace
}  // namespace ambsynth
