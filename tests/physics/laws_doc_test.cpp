// docs/laws.md against the registry: every registered law has its section, every parameter
// (of each law and of the baseline) its row with the same unit, default and bounds, and the page
// names no law the registry does not have. The page cannot go stale.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "carom/physics/law.h"
#include "carom/physics/model.h"
#include "fixtures.h"

using namespace carom;

namespace {
struct Row {
  std::string unit, defaultText, boundsText;
};

// a section's table rows by parameter name; sections by heading ("Baseline" or a law name)
struct Page {
  std::map<std::string, std::map<std::string, Row>> sections;
  std::map<std::string, bool> hasSource;
};

std::string trim(std::string s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::string unquote(std::string s) {
  s = trim(s);
  if (s.size() >= 2 && s.front() == '`' && s.back() == '`') s = s.substr(1, s.size() - 2);
  return s;
}

Page readPage(const std::string& text) {
  Page page;
  std::istringstream in(text);
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.rfind("## Baseline", 0) == 0) section = "Baseline";
    else if (line.rfind("### ", 0) == 0) section = unquote(line.substr(4));
    else if (line.rfind("## ", 0) == 0) section = "";
    if (section.empty()) continue;
    page.sections[section];  // a section with an empty table still counts
    if (line.rfind("Source:", 0) == 0) page.hasSource[section] = true;
    if (line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    for (std::string c; std::getline(ss, c, '|');) cells.push_back(trim(c));
    if (cells.size() < 5) continue;
    page.sections[section][unquote(cells[0])] = {cells[1], cells[2], cells[3]};
  }
  return page;
}

// "lo .. hi"
bool parseBounds(const std::string& text, double& lo, double& hi) {
  const auto dots = text.find("..");
  if (dots == std::string::npos) return false;
  try {
    lo = std::stod(text.substr(0, dots));
    hi = std::stod(text.substr(dots + 2));
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

void checkParams(const Page& page, const std::string& section, std::span<const ParamSpec> params) {
  INFO("docs/laws.md, section " << section);
  REQUIRE(page.sections.count(section) == 1);
  const auto& rows = page.sections.at(section);
  CHECK(rows.size() == params.size());
  for (const ParamSpec& p : params) {
    INFO("parameter " << p.name);
    auto it = rows.find(p.name);
    REQUIRE(it != rows.end());
    const Row& r = it->second;
    CHECK(r.unit == p.unit);
    if (std::isnan(p.defaultValue)) {
      CHECK(r.defaultText == "none");
    } else {
      double d = NAN;
      REQUIRE_NOTHROW(d = std::stod(r.defaultText));
      CHECK(d == p.defaultValue);
    }
    double lo = NAN, hi = NAN;
    REQUIRE(parseBounds(r.boundsText, lo, hi));
    CHECK(lo == p.lo);
    CHECK(hi == p.hi);
  }
}
}  // namespace

TEST_CASE("docs/laws.md lists every registered law and parameter as the code has them", "[physics][laws][docs]") {
  const std::string text = test::slurp(std::string(CAROM_SOURCE_DIR) + "/docs/laws.md");
  REQUIRE(!text.empty());
  const Page page = readPage(text);

  checkParams(page, "Baseline", baselineParamSpecs());
  for (const Law* law : registeredLaws()) {
    checkParams(page, law->name, law->params);
    CHECK(page.hasSource.count(law->name) == 1);  // every law says where it comes from
  }
  // no section for a law the registry does not have
  for (const auto& section : page.sections) {
    INFO("section " << section.first);
    if (section.first != "Baseline") CHECK(findLaw(section.first) != nullptr);
  }
}
