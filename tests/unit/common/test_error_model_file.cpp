// The ISCWSA terms table: the installed file reads, and every bad table is refused naming the
// line and the problem.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "mwd/common/error_model_file.hpp"

namespace mwd::common {
namespace {

constexpr const char* kHeader = "model_rev,no,code,wt_fn,magnitude,units,propagation,note\n";

core::Result<std::vector<core::survey::ErrorModel>> read(const std::string& text) {
  std::istringstream in(text);
  return read_error_models(in);
}

TEST(ErrorModelFile, ReadsModelsTermsUnitsAndPropagation) {
  // GIVEN two models, one term in degrees, quoted formula text in an ignored column
  auto models = read(std::string(kHeader) +
                     "MWD Rev4,1,DECG,AZ,0.36,deg,G,\"Max(1, 2)\"\n"
                     "MWD Rev4,2,DRFR,DREF,0.35,m,R,\n"
                     "Other,1,MBZ,MBZ,70,nT,S,\n");
  ASSERT_TRUE(models.ok()) << models.status().message();
  ASSERT_EQ(models->size(), 2u);
  // THEN terms keep their order, degrees become radians, Rev 4 takes half the first leg
  const auto& rev4 = models->at(0);
  EXPECT_EQ(rev4.name, "MWD Rev4");
  EXPECT_FALSE(rev4.first_leg_whole);
  EXPECT_TRUE(models->at(1).first_leg_whole);
  ASSERT_EQ(rev4.terms.size(), 2u);
  EXPECT_EQ(rev4.terms[0].code, "DECG");
  EXPECT_NEAR(rev4.terms[0].magnitude, 0.36 * 3.14159265358979323846 / 180.0, 1e-15);
  EXPECT_EQ(rev4.terms[0].propagation, core::survey::ErrorPropagation::kGlobal);
  EXPECT_EQ(rev4.terms[1].propagation, core::survey::ErrorPropagation::kRandom);
  EXPECT_TRUE(find_error_model(*models, "Other").ok());
  const auto missing = find_error_model(*models, "MWD Rev9");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("\"MWD Rev4\", \"Other\""), std::string::npos);
}

TEST(ErrorModelFile, RefusesBadTablesNamingTheLine) {
  const std::string h = kHeader;
  struct Case {
    std::string text;
    std::string says;
  };
  const Case cases[] = {
      {"model_rev,code,wt_fn,magnitude,units\nA,X,AZ,1,deg\n", "no column propagation"},
      {h + "A,1,X,NOSUCH,1,deg,S,\n", "line 2: term X: unknown weighting function 'NOSUCH'"},
      {h + "A,1,X,AZ,1,furlong,S,\n", "unknown magnitude unit 'furlong'"},
      {h + "A,1,X,AZ,abc,deg,S,\n", "line 2: term X magnitude"},
      {h + "A,1,X,AZ,1,deg,Q,\n", "unknown propagation 'Q'"},
      {h + "A,1,X,AZ,1,deg,S,\nA,2,X,AZ,1,deg,S,\n", "line 3: term X twice in A"},
      {h + "A,1,X,AZ,1,deg\n", "line 2: expected 8 fields, got 6"},
      {h, "no term"},
      {"", "no header"},
  };
  for (const auto& c : cases) {
    auto models = read(c.text);
    ASSERT_FALSE(models.ok()) << c.says;
    EXPECT_EQ(models.status().code(), core::StatusCode::kParseError);
    EXPECT_NE(models.status().message().find(c.says), std::string::npos)
        << models.status().message();
  }
  EXPECT_EQ(load_error_models("/nonexistent/terms.csv").status().code(),
            core::StatusCode::kIoError);
}

TEST(ErrorModelFile, TheInstalledTableHasTheThreeRevisions) {
  auto models = load_error_models(MWD_ERROR_MODELS_FILE);
  ASSERT_TRUE(models.ok()) << models.status().message();
  ASSERT_EQ(models->size(), 3u);
  EXPECT_EQ(find_error_model(*models, "MWD Rev4")->terms.size(), 27u);
  EXPECT_EQ(find_error_model(*models, "MWD Rev5.04")->terms.size(), 35u);
  EXPECT_EQ(find_error_model(*models, "MWD Rev5.10")->terms.size(), 35u);
}

}  // namespace
}  // namespace mwd::common
