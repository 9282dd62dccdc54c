#include <adaptrace/random.h>
#include <gtest/gtest.h>

TEST(RandomStream, UniformIsInUnitInterval) {
  adaptrace::RandomStream stream(42);
  for (int i = 0; i < 1000; ++i) {
    const float u = stream.Uniform(i);
    EXPECT_GE(u, 0.0f);
    EXPECT_LT(u, 1.0f);
  }
}
