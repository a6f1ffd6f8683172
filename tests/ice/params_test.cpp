// Unit tests of ice/src/params.cpp: the damping ratio from the restitution
// (docs/model.md#damping-ratio-from-restitution) and parameter validation.
#include "icedem/ice/params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

using namespace icedem::ice;

TEST(Params, DampingRatioD1) {
  EXPECT_DOUBLE_EQ(dampingRatio(1.0), 0.0);
  const double e = 0.4;
  const double z = dampingRatio(e);
  // Inverse of the damping ratio from the restitution: e = exp(-pi zeta / sqrt(1 - zeta^2)).
  EXPECT_NEAR(std::exp(-M_PI * z / std::sqrt(1 - z * z)), e, 1e-14);
  EXPECT_NEAR(z, 0.2799, 1e-4);
}

TEST(Params, BondDampingDefaultsToContactZeta) {
  IceParams p;
  EXPECT_DOUBLE_EQ(bondDampingRatio(p), dampingRatio(0.4));
  p.bond.damping_ratio = 0.1;
  EXPECT_DOUBLE_EQ(bondDampingRatio(p), 0.1);
}

TEST(Params, ValidateNamesTheKey) {
  IceParams p;
  EXPECT_NO_THROW(validate(p));
  p.length = 0.2;
  try {
    validate(p);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "ice.length (0.2 m) is smaller than one particle diameter (0.6 m)");
  }
  p = IceParams{};
  p.contact.restitution = 1.5;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = IceParams{};
  p.bond.radius_ratio = 0.0;
  try {
    validate(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ice.bond.radius_ratio"), std::string::npos);
  }
}
