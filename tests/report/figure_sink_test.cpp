// The figure sink: a chart becomes the files ChartFiles names (the PNG only when carom is built
// with the renderer), each a whole file under its own name; the link graph keeps the renderer
// free of the diagnosis and the reports in one module.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "carom/report/figure_sink.h"
#include "fixtures.h"

using namespace carom;

namespace {
plot::Figure chart() {
  plot::Figure f;
  f.width = 420;
  f.height = 300;
  f.x.label = "time (s)";
  f.y.label = "error (mm)";
  plot::Series s;
  s.label = "white";
  s.x = {0.0, 1.0, 2.0};
  s.y = {1.0, 3.0, 2.0};
  f.series.push_back(s);
  return f;
}

size_t filesIn(const std::filesystem::path& dir) {
  size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

// width and height from a PNG's IHDR chunk (big-endian at bytes 16 and 20); 0 if not a PNG
std::pair<unsigned, unsigned> pngSize(const std::string& bytes) {
  if (bytes.size() < 24 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return {0, 0};
  auto be = [&](size_t at) {
    unsigned v = 0;
    for (size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
    return v;
  };
  return {be(16), be(20)};
}
}  // namespace

TEST_CASE("the figure sink writes a chart as SVG, and as PNG beside it with the renderer", "[report][plot]") {
  const auto dir = test::tempDir("figure_sink_both");
  FigureSink sink;
  const std::string svg = (dir / "error.svg").string();
  const std::vector<std::string> written = sink.chart(chart(), svg);
  REQUIRE(!written.empty());
  CHECK(written[0] == svg);
  CHECK(test::slurp(svg).rfind("<svg", 0) == 0);
  CHECK(test::slurp(svg).find("error (mm)") != std::string::npos);
  if (FigureSink::drawsPng()) {
    REQUIRE(written.size() == 2);
    CHECK(written[1] == (dir / "error.png").string());
    CHECK(pngSize(test::slurp(written[1])) == std::pair<unsigned, unsigned>(420, 300));
  } else {
    CHECK(written.size() == 1);
  }
  CHECK(filesIn(dir) == written.size());  // no temporary left behind
}

TEST_CASE("the figure sink writes one file for PngOrSvg", "[report][plot]") {
  const auto dir = test::tempDir("figure_sink_one");
  FigureSink sink;
  const std::vector<std::string> one = sink.chart(chart(), (dir / "throw.svg").string(), ChartFiles::PngOrSvg);
  REQUIRE(one.size() == 1);
  CHECK(one[0] == (dir / (FigureSink::drawsPng() ? "throw.png" : "throw.svg")).string());
  if (FigureSink::drawsPng()) CHECK(pngSize(test::slurp(one[0])).first == 420);
  CHECK(filesIn(dir) == 1);
}

TEST_CASE("the renderer links no diagnosis and only the CLI and the Python module link the reports", "[report]") {
  // the link graph as CMakeLists.txt wrote it beside the build
  const std::string path = std::filesystem::path(CAROM_BINARY).parent_path().string() + "/carom_modules.cmake";
  std::istringstream in(test::slurp(path));
  std::map<std::string, std::set<std::string>> deps;
  const std::regex line(R"(set\(CAROM_DEPS_(\w+)\s*([^)]*)\))");
  for (std::string l; std::getline(in, l);) {
    std::smatch m;
    if (!std::regex_search(l, m, line)) continue;
    std::string list = m[2].str();  // a CMake list: names between semicolons
    std::replace(list.begin(), list.end(), ';', ' ');
    std::istringstream words(list);
    for (std::string w; words >> w;) deps[m[1].str()].insert(w);
  }
  REQUIRE(deps.count("render"));
  CHECK(deps["render"] == std::set<std::string>{"core", "table", "physics", "measure", "plot"});
  REQUIRE(deps.count("report"));
  CHECK(deps["report"].count("diagnose"));
  CHECK(deps["report"].count("render"));
  // nothing beneath the reports reaches up to them
  for (const auto& [module, links] : deps)
    if (module != "cli" && module != "python") CHECK_FALSE(links.count("report"));
}
