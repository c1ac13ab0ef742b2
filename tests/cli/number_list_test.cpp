// Number lists of command-line options (cli/number_list.h): a,b,c and start:stop:step.
#include <catch2/catch.hpp>

#include <vector>

#include "carom/core/error.h"
#include "cli/number_list.h"

using namespace carom;
using carom::cli::parseNumberList;

TEST_CASE("number lists: a,b,c and start:stop:step", "[cli][number_list]") {
  CHECK(parseNumberList("0:85:5", "test").size() == 18);
  CHECK(parseNumberList("0:85:5", "test").back() == 85.0);
  CHECK(parseNumberList("0.5, 1,2", "test") == std::vector<double>{0.5, 1.0, 2.0});
  CHECK(parseNumberList("-1,0,1", "test") == std::vector<double>{-1.0, 0.0, 1.0});
  CHECK_THROWS_AS(parseNumberList("1,x", "--speed"), InputError);
  CHECK_THROWS_AS(parseNumberList("0:10", "--angles"), InputError);
  CHECK_THROWS_AS(parseNumberList("5:0:1", "--angles"), InputError);
}
