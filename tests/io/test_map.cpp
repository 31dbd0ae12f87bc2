// Parameter maps: grid parsing, key paths, the parallel sweep against one solve per point, CSV,
// failed points as rows, the gnuplot script and the output folder.
#include "primer/io/map.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "primer/error.hpp"
#include "primer/run.hpp"
#include "support/errors.hpp"
#include "support/tolerance.hpp"

namespace {

namespace io = primer::io;
namespace fs = std::filesystem;
using primer::test::input_error_message;

std::string example(const char* name) { return std::string(PRIMER_SOURCE_DIR) + "/examples/attitude/" + name; }

// A minimal RFC 4180 reader: rows of cells, quotes removed.
std::vector<std::vector<std::string>> read_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"') cell += '"', ++i;
      else if (ch == '"') quoted = false;
      else cell += ch;
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      row.push_back(cell), cell.clear();
    } else if (ch == '\n') {
      row.push_back(cell), cell.clear();
      rows.push_back(row), row.clear();
    } else {
      cell += ch;
    }
  }
  return rows;
}

double to_double(const std::string& s) {
  double v = std::nan("");
  std::from_chars(s.data(), s.data() + s.size(), v);
  return v;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return c;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(Map, GridParsesKeyRangeAndCount) {
  const auto g = io::parse_grid("x0[2]=-0.3:0.3:7");
  EXPECT_EQ(g.key, "x0[2]");
  EXPECT_EQ(g.n, 7u);
  EXPECT_EQ(g.value(0), -0.3);
  EXPECT_EQ(g.value(6), 0.3);  // the last point is HI exactly
  // Interior points are the decimals a user would type (rounded to 15 digits), symmetric about 0.
  EXPECT_EQ(g.value(3), 0.0);
  EXPECT_EQ(g.value(1), -0.2);
  EXPECT_EQ(g.value(5), 0.2);
  EXPECT_EQ(io::parse_grid("a=-0.3:0.3:5").value(3), 0.15);
  EXPECT_EQ(io::parse_grid("a=0.05:0.3:6").value(2), 0.15);
  const auto fine = io::parse_grid("a=1:1.000000000000001:5");  // finer than 15 digits: not rounded
  for (std::size_t i = 1; i < 5; ++i) EXPECT_LT(fine.value(i - 1), fine.value(i)) << i;
  const auto third = io::parse_grid("a=0:1:4");
  EXPECT_TRUE(primer::test::near(third.value(1), 1.0 / 3.0, 1e-15));
  const auto t = io::parse_grid("T=2:1e0:2");  // descending and exponent forms
  EXPECT_EQ(t.lo, 2.0);
  EXPECT_EQ(t.hi, 1.0);
}

TEST(Map, MalformedGridNamesTheKeyTheFormAndTheValue) {
  for (const char* bad : {"T=1:2", "T=a:2:3", "T=1:2:1", "T=1:1:3", "T=1:2:3.5", "T=1:2:3:4", "T=nan:1:3",
                          "T=1:inf:3", "T=1:2:-3", "T=1:2:"}) {
    const auto msg = input_error_message([&] { io::parse_grid(bad); });
    EXPECT_NE(msg.find("--grid: 'T' must be KEY=LO:HI:N"), std::string::npos) << bad << ": " << msg;
    EXPECT_NE(msg.find(std::string("got '") + bad + "'"), std::string::npos) << bad << ": " << msg;
  }
  for (const char* bad : {"=1:2:3", "T"})
    EXPECT_NE(input_error_message([&] { io::parse_grid(bad); }).find("'KEY' must be KEY=LO:HI:N"), std::string::npos);
  for (const char* bad : {"x0[=0:1:3", "x0[a]=0:1:3", "[0]=0:1:3", "a..b=0:1:3", "x0[1]b=0:1:3"}) {
    const auto msg = input_error_message([&] { io::parse_grid(bad); });
    EXPECT_NE(msg.find("key path"), std::string::npos) << bad << ": " << msg;
  }
}

TEST(Map, KeyPathsSetVectorElementsNestedKeysAndNewKeys) {
  auto doc = io::parse_yaml("x0: [1, 2, 3]\nm: {a: [4, 5], b: 6}\nmode: fuel\n", "t");
  io::set_key_path(doc, "x0[2]", 0.5);
  io::set_key_path(doc, "m.a[0]", -1.0);
  io::set_key_path(doc, "m.b", 7.0);
  io::set_key_path(doc, "T", 2.0);  // absent: added
  EXPECT_EQ(doc["x0"], io::json::parse("[1, 2, 0.5]"));
  EXPECT_EQ(doc["m"]["a"], io::json::parse("[-1, 5]"));
  EXPECT_EQ(doc["m"]["b"].get<double>(), 7.0);
  EXPECT_EQ(doc["T"].get<double>(), 2.0);

  auto msg = input_error_message([&] { io::set_key_path(doc, "x0[3]", 1.0); });
  EXPECT_NE(msg.find("'x0[3]' must be an element of a list (x0 has 3 elements), got index 3"), std::string::npos) << msg;
  msg = input_error_message([&] { io::set_key_path(doc, "mode", 1.0); });
  EXPECT_NE(msg.find("'mode' must be a numeric key, got 'fuel'"), std::string::npos) << msg;
  msg = input_error_message([&] { io::set_key_path(doc, "x0", 1.0); });
  EXPECT_NE(msg.find("'x0' must be a numeric key, got [1"), std::string::npos) << msg;
  msg = input_error_message([&] { io::set_key_path(doc, "T[0]", 1.0); });
  EXPECT_NE(msg.find("'T[0]' must be an element of a list"), std::string::npos) << msg;
  msg = input_error_message([&] { io::set_key_path(doc, "m.b.c", 1.0); });
  EXPECT_NE(msg.find("'m.b.c' must be a key of a mapping, got 'm.b' = 7"), std::string::npos) << msg;
}

TEST(Map, SweepRejectsAKeyThatIsNotNumericBeforeSolving) {
  const auto doc = io::load_problem_file(example("pitch_time.yaml"));
  auto msg = input_error_message([&] { io::run_map(doc, {io::parse_grid("criterion=0:1:3")}); });
  EXPECT_NE(msg.find("'criterion' must be a numeric key, got 'time'"), std::string::npos) << msg;
  msg = input_error_message([&] { io::run_map(doc, {io::parse_grid("x0[2]=0:1:3")}); });
  EXPECT_NE(msg.find("x0 has 2 elements"), std::string::npos) << msg;
  msg = input_error_message([&] { io::run_map(doc, {io::parse_grid("T=0:1:3"), io::parse_grid("T=0:1:3")}); });
  EXPECT_NE(msg.find("'T' twice"), std::string::npos) << msg;
  msg = input_error_message([&] { io::run_map(doc, {io::parse_grid("colour=0:1:3")}); });
  EXPECT_NE(msg.find("every point of the grid is invalid input; the first: "), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'colour'"), std::string::npos) << msg;
  msg = input_error_message([&] { io::run_map(doc, {}); });
  EXPECT_NE(msg.find("once or twice"), std::string::npos) << msg;
}

// The CSV of a 3 x 3 time-optimal pitch map against one solve_problem call per point with x0
// written directly into the document (no key path), and against the closed form of eq. (1.20).
TEST(Map, CsvOfAPitchMapMatchesIndividualSolves) {
  const auto doc = io::load_problem_file(example("pitch_time.yaml"));
  const std::vector<io::grid_axis> axes = {io::parse_grid("x0[0]=-0.3:0.3:3"), io::parse_grid("x0[1]=-0.2:0.4:3")};
  const auto r = io::run_map(doc, axes);
  const auto rows = read_csv(io::map_csv(r));
  ASSERT_EQ(rows.size(), 10u);
  const auto& h = rows[0];
  EXPECT_EQ(h[0], "x0[0]");
  EXPECT_EQ(h[1], "x0[1]");
  EXPECT_EQ(h[2], "status");
  for (const char* c : {"mode", "settling_time", "pmp_checks.max_condition_violation", "summary.residual_norm"})
    EXPECT_NE(std::find(h.begin(), h.end(), c), h.end()) << c;
  EXPECT_EQ(std::find(h.begin(), h.end(), "x0"), h.end());  // lists are skipped
  const double x5s[] = {-0.3, 0.0, 0.3}, x6s[] = {-0.2, 0.1, 0.4};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      const auto& row = rows[1 + i * 3 + j];  // first key slowest
      ASSERT_EQ(row.size(), h.size());
      const double x5 = x5s[i], x6 = x6s[j];
      EXPECT_EQ(to_double(row[0]), x5) << row[0];
      EXPECT_EQ(to_double(row[1]), x6) << row[1];
      auto single = doc;
      single["x0"] = {to_double(row[0]), to_double(row[1])};
      const auto s = primer::solve_problem(single);
      EXPECT_EQ(row[column(h, "status")], primer::solve::to_string(s.summary.status));
      EXPECT_EQ(row[column(h, "message")], s.summary.reason);
      EXPECT_EQ(to_double(row[column(h, "cost")]), s.cost);  // shortest round-trip text: exact
      EXPECT_EQ(row[column(h, "mode")], s.fields["mode"].get<std::string>());
      EXPECT_EQ(to_double(row[column(h, "pmp_checks.max_condition_violation")]),
                s.fields["pmp_checks"]["max_condition_violation"].get<double>());
      // Eq. (1.20): the switching curve x5 = -x6|x6|/2 separates Mode I (above) and Mode II.
      const double sigma = x5 + x6 * std::abs(x6) / 2.0;
      const double t = sigma > 0 ? x6 + std::sqrt(2 * x6 * x6 + 4 * x5)
                       : sigma < 0 ? -x6 + std::sqrt(2 * x6 * x6 - 4 * x5) : std::abs(x6);
      EXPECT_TRUE(primer::test::near(to_double(row[column(h, "cost")]), t, 1e-13, 1e-15)) << x5 << " " << x6;
    }
}

// With c = 0 (eq. 1.9 without gyroscopic coupling) roll and yaw are two double integrators: the
// least settling time is the slower axis', 2 sqrt(|x|) from rest (eq. 1.20 with x6 = 0), and the
// faster axis waits. A map over x1^0 and x3^0 (key paths x0[0], x0[2]) against that formula.
TEST(Map, UncoupledRollYawMapIsTheSlowerDoubleIntegrator) {
  auto doc = io::load_problem_file(example("roll_yaw_time.yaml"));
  io::apply_override(doc, "c=0");
  const auto r = io::run_map(doc, {io::parse_grid("x0[0]=-0.3:0.2:5"), io::parse_grid("x0[2]=-0.1:0.3:5")});
  ASSERT_EQ(r.points.size(), 25u);
  for (const auto& p : r.points) {
    ASSERT_EQ(p.status, "optimal") << p.message;
    const double t = std::max(2 * std::sqrt(std::abs(p.at[0])), 2 * std::sqrt(std::abs(p.at[1])));
    EXPECT_TRUE(primer::test::near(p.cost, t, 1e-14)) << p.at[0] << " " << p.at[1];
  }
}

TEST(Map, OrderIsTheGridOrderWhateverTheThreadCount) {
  const auto doc = io::load_problem_file(example("roll_yaw_time.yaml"));
  const std::vector<io::grid_axis> axes = {io::parse_grid("x0[0]=-0.2:0.2:6"), io::parse_grid("x0[2]=-0.1:0.15:5")};
  io::map_options one, many;
  one.threads = 1;
  many.threads = 7;  // more workers than cores: the schedule interleaves
  const auto a = io::run_map(doc, axes, one);
  const auto b = io::run_map(doc, axes, many);
  EXPECT_EQ(a.threads, 1u);
  EXPECT_EQ(b.threads, 7u);
  ASSERT_EQ(b.points.size(), 30u);
  EXPECT_EQ(a.columns, b.columns);
  for (std::size_t p = 0; p < 30; ++p) {
    EXPECT_EQ(b.points[p].at[0], axes[0].value(p / 5));
    EXPECT_EQ(b.points[p].at[1], axes[1].value(p % 5));
    EXPECT_EQ(a.points[p].status, b.points[p].status) << p;
    EXPECT_EQ(a.points[p].mode, b.points[p].mode) << p;
    EXPECT_EQ(a.points[p].cost, b.points[p].cost) << p;
  }
}

TEST(Map, FailedPointsAreRowsWithTheirStatusAndMessage) {
  auto doc = io::load_problem_file(example("pitch_fuel.yaml"));
  io::apply_override(doc, "x0=[0.3,0]");
  // Minimum settling time sqrt(4 * 0.3) = 1.0954 (eq. 1.20): T = 0.5 is infeasible, T = -1
  // invalid input, T = 2 and 3.5 optimal.
  const auto r = io::run_map(doc, {io::parse_grid("T=-1:3.5:4")});
  ASSERT_EQ(r.points.size(), 4u);
  EXPECT_EQ(r.points[0].status, "invalid_input");
  EXPECT_NE(r.points[0].message.find("'T'"), std::string::npos) << r.points[0].message;
  EXPECT_EQ(r.points[1].status, "infeasible");
  EXPECT_NE(r.points[1].message.find("1.0954"), std::string::npos) << r.points[1].message;
  EXPECT_EQ(r.points[2].status, "optimal");
  EXPECT_EQ(r.points[3].status, "optimal");
  const auto rows = read_csv(io::map_csv(r));
  ASSERT_EQ(rows.size(), 5u);
  const auto& h = rows[0];
  for (std::size_t p = 1; p < 5; ++p) ASSERT_EQ(rows[p].size(), h.size()) << p;
  EXPECT_EQ(rows[1][column(h, "cost")], "");
  EXPECT_EQ(rows[2][column(h, "cost")], "");
  EXPECT_EQ(rows[1][column(h, "status")], "invalid_input");
  EXPECT_EQ(rows[1][column(h, "message")], r.points[0].message);
  EXPECT_EQ(rows[2][column(h, "message")], r.points[1].message);
  auto at_two = doc;
  at_two["T"] = 2.0;
  EXPECT_EQ(to_double(rows[3][column(h, "cost")]), primer::solve_problem(at_two).cost);
  const auto counts = r.status_counts();
  EXPECT_EQ(counts.at("infeasible"), 1u);
  EXPECT_EQ(counts.at("invalid_input"), 1u);
  EXPECT_EQ(counts.at("optimal"), 2u);
  const auto j = io::map_summary(r);
  EXPECT_EQ(j["status_counts"]["optimal"], 2);
  EXPECT_EQ(j["points"], 4);
  // Fuel falls as the settling time grows: the least fuel at T = 3.5, the most at T = 2.
  EXPECT_EQ(j["cost_min"].get<double>(), r.points[3].cost);
  EXPECT_EQ(j["cost_min_at"]["T"].get<double>(), 3.5);
  EXPECT_EQ(j["cost_max_at"]["T"].get<double>(), 2.0);
}

TEST(Map, ProgressIsReportedOnTheCallingThreadAndEndsAtTheTotal) {
  const auto doc = io::load_problem_file(example("pitch_time.yaml"));
  std::vector<std::size_t> seen;
  io::map_options o;
  o.progress = [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(total, 20u);
    seen.push_back(done);
  };
  io::run_map(doc, {io::parse_grid("x0[0]=0.1:0.5:20")}, o);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), 20u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
}

TEST(Map, CsvQuotesStringsAndFlattensNestedObjects) {
  io::map_result r;
  r.axes = {io::parse_grid("a=0:1:2")};
  r.columns = {"status", "message", "cost", "mode", "checks.x"};
  io::map_point p;
  p.at = {0.0};
  p.status = "optimal";
  p.message = "say \"hi\", twice";
  p.cost = 0.1;
  p.cells = {{"mode", "\"I.2\""}, {"checks.x", "1e-300"}};
  io::map_point q = p;
  q.at = {1.0};
  q.status = "error";
  q.cost = std::nan("");
  q.cells.clear();
  r.points = {p, q};
  EXPECT_EQ(io::map_csv(r),
            "a,status,message,cost,mode,checks.x\n"
            "0,optimal,\"say \"\"hi\"\", twice\",0.1,\"I.2\",1e-300\n"
            "1,error,\"say \"\"hi\"\", twice\",,,\n");
}

// Mode labels at the centroids of their regions, computed here from the points.
TEST(Map, GnuplotScriptLabelsEachModeAtItsCentroid) {
  const auto doc = io::load_problem_file(example("pitch_time.yaml"));
  const auto r = io::run_map(doc, {io::parse_grid("x0[0]=-0.3:0.3:5"), io::parse_grid("x0[1]=-0.3:0.3:5")});
  const auto gp = io::map_gnuplot_script(r, "pitch");
  for (const char* mode : {"I", "II"}) {
    double sx = 0, sy = 0;
    int n = 0;
    for (const auto& p : r.points)
      if (p.mode == mode) sx += p.at[0], sy += p.at[1], ++n;
    ASSERT_GT(n, 0) << mode;
    const std::string needle = std::string("'") + mode + "' at ";
    const auto at = gp.find(needle);
    ASSERT_NE(at, std::string::npos) << mode;
    std::istringstream in(gp.substr(at + needle.size()));
    double x = 0, y = 0;
    char comma = 0;
    in >> x >> comma >> y;
    EXPECT_TRUE(primer::test::near(x, sx / n, 1e-15, 1e-15)) << mode;
    EXPECT_TRUE(primer::test::near(y, sy / n, 1e-15, 1e-15)) << mode;
  }
  EXPECT_NE(gp.find("set output 'map.png'"), std::string::npos);
  EXPECT_NE(gp.find("set table $contours"), std::string::npos);
  const auto line = io::map_gnuplot_script(io::run_map(doc, {io::parse_grid("x0[0]=-0.3:0.3:5")}), "pitch 1-D");
  EXPECT_NE(line.find("$data using 1:2 with lines"), std::string::npos);
  EXPECT_EQ(line.find("$contours"), std::string::npos);
}

bool has_gnuplot() { return std::system("gnuplot --version > /dev/null 2>&1") == 0; }

TEST(Map, OutputFolderWithoutGnuplotKeepsTheCsvAndScriptAndSaysHowToGetThePng) {
  const auto doc = io::load_problem_file(example("pitch_time.yaml"));
  const auto r = io::run_map(doc, {io::parse_grid("x0[0]=-0.3:0.3:4"), io::parse_grid("x0[1]=-0.3:0.3:3")});
  const fs::path dir = fs::temp_directory_path() / "primer_test_map";
  fs::remove_all(dir);
  const auto files = io::write_map_dir(r, dir, "t", "primer-no-such-gnuplot");
  EXPECT_FALSE(files.png);
  ASSERT_EQ(files.warnings.size(), 1u);
  EXPECT_NE(files.warnings[0].find("apt-get install gnuplot-nox"), std::string::npos) << files.warnings[0];
  for (const char* f : {"map.csv", "map.gp", "map.json"}) EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "map.png"));
  EXPECT_FALSE(fs::exists(dir / "gnuplot.log"));
  std::ifstream csv(dir / "map.csv");
  std::stringstream text;
  text << csv.rdbuf();
  EXPECT_EQ(text.str(), io::map_csv(r));
  std::ifstream js(dir / "map.json");
  const auto j = io::json::parse(js);
  EXPECT_EQ(j["points"], 12);
  EXPECT_EQ(j["png"], false);
  // No staging folder is left beside the result.
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
    EXPECT_EQ(e.path().filename().string().find("primer_test_map."), std::string::npos) << e.path();
  if (has_gnuplot()) {
    const auto with = io::write_map_dir(r, dir, "t");
    EXPECT_TRUE(with.png) << (with.warnings.empty() ? "" : with.warnings[0]);
    std::ifstream png(dir / "map.png", std::ios::binary);
    char sig[8] = {};
    png.read(sig, 8);
    EXPECT_EQ(std::string(sig, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  }
  fs::remove_all(dir);
}

}  // namespace
