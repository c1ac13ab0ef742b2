// The JSON pieces of the diagnosis reports: missing numbers as null, files written whole.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "carom/diagnose/json_report.h"
#include "fixtures.h"

using namespace carom;

TEST_CASE("jsonNumber: finite numbers as they are, NaN and infinities as null", "[diagnose]") {
  CHECK(jsonNumber(0.00068).get<double>() == 0.00068);
  CHECK(jsonNumber(-2.5).get<double>() == -2.5);
  CHECK(jsonNumber(NAN).is_null());
  CHECK(jsonNumber(INFINITY).is_null());
  CHECK(jsonNumber(-INFINITY).is_null());
}

TEST_CASE("writeJsonFile: indented by two, a final newline, no temporary file left", "[diagnose]") {
  const std::filesystem::path dir = test::tempDir("json_report");
  const nlohmann::json j = {{"rmse_m", jsonNumber(0.0012)}, {"noise_floor_m", jsonNumber(NAN)}};
  writeJsonFile((dir / "report.json").string(), j);
  CHECK(test::slurp((dir / "report.json").string()) == j.dump(2) + "\n");
  size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  CHECK(files == 1);
}
