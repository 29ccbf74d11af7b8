#include "name_pattern.h"

#include <gtest/gtest.h>

#include <string>

namespace keyfit {
namespace {

TEST(NamePattern, LettersInAnyCaseAndWildcards) {
  EXPECT_TRUE(name_matches("hips", "Hips"));
  EXPECT_FALSE(name_matches("hips", "Hips2"));
  EXPECT_TRUE(name_matches("*foot*", "LeftFoot"));
  EXPECT_TRUE(name_matches("*foot*", "RightFoot_End"));
  EXPECT_FALSE(name_matches("*foot*", "LeftToeBase"));
  EXPECT_TRUE(name_matches("Left?oot", "LeftFoot"));
  EXPECT_FALSE(name_matches("Left?oot", "LeftFt"));
  EXPECT_TRUE(name_matches("*", ""));
  EXPECT_FALSE(name_matches("", "a"));
  EXPECT_TRUE(name_matches("l*t*e", "LeftToe"));
  EXPECT_FALSE(name_matches("l*t*x", "LeftToe"));
  EXPECT_TRUE(name_matches("**a**", "bab"));
}

TEST(NamePattern, ManyStarsStayFast) {
  const std::string name(2000, 'a');
  EXPECT_FALSE(name_matches("*a*a*a*a*a*a*a*a*a*a*b", name));
  EXPECT_TRUE(name_matches("*a*a*a*a*a*a*a*a*a*a", name));
}

}  // namespace
}  // namespace keyfit
