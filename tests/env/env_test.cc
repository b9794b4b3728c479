#include <gtest/gtest.h>
TEST(EnvBuild, Links) {}
