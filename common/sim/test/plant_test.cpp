#include "sim/kite_plant.hpp"

#include <gtest/gtest.h>

TEST(KitePlant, DefaultsValidate) { EXPECT_EQ(kite::sim::SimSettings{}.validate(), ""); }
