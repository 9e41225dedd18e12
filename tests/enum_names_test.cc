// The names users type (flags, network configs) and reports print come from
// one table per enum: each value's name parses back to it, an unknown name
// is refused, and an error lists exactly the names that parse.
#include "core/internal/enum_names.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "core/internal/map_index.h"
#include "solvers/calibrate.h"
#include "solvers/internal/icp.h"
#include "solvers/internal/pose_fit.h"

namespace lrfcal {
namespace {

std::vector<std::string> Split(const std::string& list) {
  std::vector<std::string> names;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    if (!name.empty() && name[0] == ' ') name.erase(0, 1);
    names.push_back(name);
  }
  return names;
}

TEST(EnumNames, EveryListedNameParsesAndEveryValueNamesItself) {
  for (const std::string& name : Split(MethodNames())) {
    Method m;
    ASSERT_TRUE(ParseMethod(name, &m)) << name;
    EXPECT_EQ(MethodName(m), name);
  }
  EXPECT_EQ(MethodNames(), "auto, icp, sweep, voting, vertex, grid, bnb");
  for (const std::string& name : Split(LossNames())) {
    LossType l;
    ASSERT_TRUE(ParseLoss(name, &l)) << name;
    EXPECT_EQ(LossName(l), name);
  }
  EXPECT_EQ(LossNames(), "trimmed, huber, cauchy, none");
  for (const std::string& name : Split(CorrespondenceNames())) {
    Correspondence c;
    ASSERT_TRUE(ParseCorrespondence(name, &c)) << name;
    EXPECT_EQ(CorrespondenceName(c), name);
  }
  // An alias parses to its value, which keeps its first name.
  EXPECT_EQ(IcpMetricNames(), "point_to_point, svd, point_to_line");
  IcpMetric metric = IcpMetric::kPointToLine;
  ASSERT_TRUE(ParseIcpMetric("svd", &metric));
  EXPECT_EQ(metric, IcpMetric::kPointToPoint);
  EXPECT_STREQ(IcpMetricName(metric), "point_to_point");
}

TEST(EnumNames, AnUnknownNameIsRefusedAndLeavesTheValue) {
  Method method = Method::kGrid;
  EXPECT_FALSE(ParseMethod("Grid", &method));  // names are case-sensitive
  EXPECT_EQ(method, Method::kGrid);
  Correspondence correspondence = Correspondence::kSampledPoint;
  EXPECT_FALSE(ParseCorrespondence("", &correspondence));
  EXPECT_EQ(correspondence, Correspondence::kSampledPoint);
  enum class Colour { kRed, kBlue };
  constexpr internal::NamedValue<Colour> kOnlyRed[] = {{Colour::kRed, "red"}};
  EXPECT_STREQ(internal::NameIn(kOnlyRed, Colour::kBlue), "?");
}

}  // namespace
}  // namespace lrfcal
