#include "mapper/json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "mapper/error.h"
#include "mapper/text.h"

namespace rbpf::mapper {
namespace {

TEST(WriteJson, OneLineLayoutAndNumbersAsPrintfG) {
  Json j;
  j["name"] = "a\"b";
  j["count"] = 61;
  j["big"] = std::uint64_t{18446744073709551615u};
  j["coverage"] = 1.0;  // a float that is whole: written as %g writes it
  j["x"] = 0.027077712;
  j["tiny"] = 3.552713678800501e-15;
  j["large"] = 1234567.0;
  j["inf"] = std::numeric_limits<double>::infinity();
  j["nan"] = std::nan("");
  j["none"] = nullptr;
  j["flag"] = true;
  j["pose"] = Json::array({2.0, 7.0, -0.5});
  j["terms"] = Json{{"gain", 818.712}, {"tier", 2.0}};
  j["empty"] = Json::array();
  j["nothing"] = Json::object();
  EXPECT_EQ(WriteJson(j),
            "{\"name\": \"a\\\"b\", \"count\": 61, \"big\": 18446744073709551615, \"coverage\": 1, "
            "\"x\": 0.0270777, \"tiny\": 3.55271e-15, \"large\": 1.23457e+06, \"inf\": null, "
            "\"nan\": null, \"none\": null, \"flag\": true, \"pose\": [2, 7, -0.5], \"terms\": "
            "{\"gain\": 818.712, \"tier\": 2}, \"empty\": [], \"nothing\": {}}");
  // Every number as JsonNumber writes it, with the digits asked for.
  EXPECT_EQ(WriteJson(Json(0.027077712), {-1, 15}), JsonNumber(0.027077712, 15));
}

TEST(WriteJson, IndentedTopLevelAndFixedDecimals) {
  const Json j{{"a", 1}, {"b", Json{{"c", 0.5}}}};
  EXPECT_EQ(WriteJson(j, {/*indent=*/2}), "{\n  \"a\": 1,\n  \"b\": {\"c\": 0.5}\n}");
  EXPECT_EQ(WriteJson(Json{{"m", 0.0920571234}}, {-1, 6, /*fixed=*/true}), "{\"m\": 0.092057}");
  EXPECT_EQ(WriteJson(Json::object(), {2}), "{}");
}

TEST(WriteJson, TextThatIsNotUtf8StaysValidJson) {
  const std::string bad = std::string("log \"x") + '\xff' + "\\";
  const std::string text = WriteJson(Json{{"token", bad}});
  const Json back = ParseJson(text, "t");
  EXPECT_EQ(back["token"].get<std::string>(), "log \"x\xef\xbf\xbd\\");  // U+FFFD
}

TEST(WriteJson, ReadsBackWhatItWrote) {
  Json j;
  j["id"] = "house.ig.s1";
  j["seed"] = 1;
  j["wall_s"] = 8.483167933;
  j["sets"] = Json::array({"mapper.particles=10"});
  const Json back = ParseJson(WriteJson(j, {-1, 15}), "run.json");
  EXPECT_EQ(back, j);
}

TEST(ParseJson, NamesTheFileAndLineOfBadInput) {
  try {
    ParseJson("{\"a\": 1,\n \"b\": }", "x.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("x.json:2: malformed JSON: ", 0), 0u) << e.what();
  }
  EXPECT_THROW(ParseJson("[1, 2]", "y.json"), InputError);  // not an object
  EXPECT_NO_THROW(ParseJson("[1, 2]", "y.json", /*want_object=*/false));
  EXPECT_THROW(ParseJson("", "z.json"), InputError);
  EXPECT_THROW(ParseJson("{\"a\": 1} trailing", "z.json"), InputError);
}

TEST(ScalarText, GivesBackTheTextTheNumberWasWrittenWith) {
  // Written with 6 significant digits (summary.json) or 15 (run.json), read back as written.
  for (const double v : {0.0270777, 70268.4, 1.0, 120000.0, 1.5e6, 3.55271e-15, -14.712})
    EXPECT_EQ(ScalarText(ParseJson("[" + JsonNumber(v) + "]", "t", false)[0]), JsonNumber(v)) << v;
  for (const double v : {8.483167933, 10.881957617, 0.1 + 0.2})
    EXPECT_EQ(ScalarText(ParseJson("[" + JsonNumber(v, 15) + "]", "t", false)[0]),
              JsonNumber(v, 15))
        << v;
  EXPECT_EQ(ScalarText(Json(61)), "61");
  EXPECT_EQ(ScalarText(Json("complete")), "complete");
  EXPECT_EQ(ScalarText(Json(nullptr)), "");
  EXPECT_EQ(ScalarText(Json(false)), "false");
}

}  // namespace
}  // namespace rbpf::mapper
