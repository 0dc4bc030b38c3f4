#include <gtest/gtest.h>
TEST(KiteMsgsCdr, Placeholder) { GTEST_SKIP() << "written later"; }
