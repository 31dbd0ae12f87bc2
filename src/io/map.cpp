#include "primer/io/map.hpp"


#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <fstream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "primer/error.hpp"
#include "primer/io/report.hpp"
#include "primer/run.hpp"

namespace primer::io {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

const char* const grid_form = "KEY=LO:HI:N (LO, HI finite numbers, LO != HI, N an integer >= 2)";

// Shortest text that reads back as the same double; empty for NaN and infinities.
std::string number_text(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string();
}

// `s` between quote characters q, each q inside doubled (CSV's "" and gnuplot's '').
std::string quoted(const std::string& s, char q) {
  std::string out(1, q);
  for (char ch : s) {
    if (ch == q) out += q;
    out += ch;
  }
  return out + q;
}

std::string csv_quote(const std::string& s) { return quoted(s, '"'); }

// One segment of a key path: a mapping key or a list index.
struct path_step {
  std::string key;
  std::size_t index = 0;
  bool is_index = false;
};

std::vector<path_step> parse_path(const std::string& path) {
  auto bad = [&](const std::string& why) -> std::vector<path_step> {
    throw input_error(path, "key path '" + path + "': " + why +
                                " (allowed: name, a.b, x0[2], a.b[1]; indices from 0)");
  };
  std::vector<path_step> steps;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      if (steps.empty()) return bad("an index must follow a key");
      const auto close = path.find(']', i);
      if (close == std::string::npos) return bad("'[' without ']'");
      const std::string digits = path.substr(i + 1, close - i - 1);
      std::size_t index = 0;
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
      if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size())
        return bad("index '" + digits + "' is not a non-negative integer");
      steps.push_back({"", index, true});
      i = close + 1;
      if (i < path.size() && path[i] != '[' && path[i] != '.') return bad("'.' or '[' expected after ']'");
    } else {
      if (path[i] == '.') {
        if (steps.empty()) return bad("empty key");
        ++i;
      }
      const auto end = path.find_first_of(".[", i);
      const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
      if (key.empty() || key.find(']') != std::string::npos) return bad("empty or malformed key");
      steps.push_back({key, 0, false});
      i = end == std::string::npos ? path.size() : end;
    }
  }
  if (steps.empty()) return bad("empty key");
  return steps;
}

std::string describe(const json& v) { return v.is_string() ? "'" + v.get<std::string>() + "'" : v.dump(); }

// Flattens the scalar members of an object into CSV cells, nested objects with dots; lists are
// skipped (their length varies over a map).
void flatten(const json& obj, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& cells) {
  for (const auto& [k, v] : obj.items()) {
    const std::string name = prefix.empty() ? k : prefix + "." + k;
    if (v.is_object())
      flatten(v, name, cells);
    else if (v.is_string())
      cells.emplace_back(name, csv_quote(v.get<std::string>()));
    else if (v.is_boolean())
      cells.emplace_back(name, v.get<bool>() ? "1" : "0");
    else if (v.is_number())
      cells.emplace_back(name, number_text(v.get<double>()));
    else if (v.is_null())
      cells.emplace_back(name, "");
  }
}

map_point solve_point(const json& base, const std::vector<grid_axis>& axes, std::size_t p) {
  map_point pt;
  pt.cost = nan;
  json doc = base;
  std::size_t rest = p;
  pt.at.resize(axes.size());
  for (std::size_t a = axes.size(); a-- > 0;) {
    pt.at[a] = axes[a].value(rest % axes[a].n);
    rest /= axes[a].n;
  }
  try {
    for (std::size_t a = 0; a < axes.size(); ++a) set_key_path(doc, axes[a].key, pt.at[a]);
    const report r = solve_problem(doc);
    pt.status = solve::to_string(r.summary.status);
    pt.message = r.summary.reason;
    if (r.summary.status == solve::status::optimal) pt.cost = r.cost;
    json j = r.to_json();
    if (j.contains("mode") && j["mode"].is_string()) pt.mode = j["mode"].get<std::string>();
    std::string warnings;
    for (const auto& w : r.warnings) warnings += (warnings.empty() ? "" : "; ") + w;
    j["summary"].erase("report");  // the message and the numeric columns carry it
    for (const char* k : {"problem", "status", "message", "cost", "warnings"}) j.erase(k);
    pt.cells.emplace_back("warnings", csv_quote(warnings));
    flatten(j, "", pt.cells);
  } catch (const input_error& e) {
    pt.status = "invalid_input";
    pt.message = e.what();
    pt.field = e.field();
  } catch (const std::exception& e) {
    pt.status = "error";
    pt.message = e.what();
  }
  return pt;
}

// A round step (1, 2 or 5 times a power of ten) giving about `levels` contours over [lo, hi].
double nice_step(double lo, double hi, int levels) {
  const double raw = (hi - lo) / levels;
  if (!(raw > 0.0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

std::string gp_quote(const std::string& s) { return quoted(s, '\''); }

// Distinct region colours (Okabe-Ito, ColorBrewer Set3 and Dark2, two Tableau); unsolved points
// are grey. More modes than colours reuse them, in order.
const std::vector<std::string>& palette() {
  static const std::vector<std::string> colours = {
      "#E69F00", "#56B4E9", "#009E73", "#F0E442", "#0072B2", "#D55E00", "#CC79A7",
      "#8DD3C7", "#BEBADA", "#FB8072", "#80B1D3", "#FDB462", "#B3DE69", "#FCCDE5", "#BC80BD",
      "#CCEBC5", "#FFED6F", "#1B9E77", "#7570B3", "#E7298A", "#66A61E", "#A6761D", "#8C564B", "#17BECF"};
  return colours;
}

}  // namespace

double grid_axis::value(std::size_t i) const {
  if (i == 0) return lo;
  if (i + 1 >= n) return hi;
  // Rounded to 15 significant digits, the grid point a user would type: -0.3:0.3:5 gives 0.15,
  // not lo + 3 step = 0.14999999999999997 (a change below 1e-15 relative).
  const long double t = static_cast<long double>(i) / static_cast<long double>(n - 1);
  const auto raw = static_cast<double>(static_cast<long double>(lo) + (static_cast<long double>(hi) - lo) * t);
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, raw, std::chars_format::general, 15);
  double out = raw;
  if (ec == std::errc()) std::from_chars(buf, end, out);
  // A grid too fine for 15 digits keeps the unrounded point.
  const double step = std::abs(hi - lo) / static_cast<double>(n - 1);
  return std::abs(out - raw) <= 1e-6 * step ? out : raw;
}

grid_axis parse_grid(std::string_view text) {
  const std::string s(text);
  const auto eq = s.find('=');
  const std::string key = eq == std::string::npos ? "" : s.substr(0, eq);
  auto bad = [&]() -> grid_axis {
    throw_input_error("--grid", key.empty() ? std::string("KEY") : key, grid_form, "'" + s + "'");
  };
  if (eq == std::string::npos || eq == 0) return bad();
  const std::string range = s.substr(eq + 1);
  const auto c1 = range.find(':');
  const auto c2 = c1 == std::string::npos ? std::string::npos : range.find(':', c1 + 1);
  if (c2 == std::string::npos || range.find(':', c2 + 1) != std::string::npos) return bad();
  grid_axis g;
  g.key = key;
  auto number = [&](const std::string& t, double& out) {
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
    return !t.empty() && ec == std::errc() && end == t.data() + t.size() && std::isfinite(out);
  };
  const std::string n_text = range.substr(c2 + 1);
  const auto [end, ec] = std::from_chars(n_text.data(), n_text.data() + n_text.size(), g.n);
  if (!number(range.substr(0, c1), g.lo) || !number(range.substr(c1 + 1, c2 - c1 - 1), g.hi) ||
      n_text.empty() || ec != std::errc() || end != n_text.data() + n_text.size() || g.n < 2 || g.lo == g.hi)
    return bad();
  parse_path(key);  // a malformed key path is named here, before any solve
  return g;
}

void set_key_path(json& doc, const std::string& path, double value) {
  const auto steps = parse_path(path);
  json* node = &doc;
  std::string where;  // the path walked so far
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const auto& step = steps[s];
    const bool last = s + 1 == steps.size();
    if (step.is_index) {
      if (!node->is_array() || step.index >= node->size())
        throw_input_error("--grid", path,
                          "an element of a list (" + where + " has " +
                              (node->is_array() ? std::to_string(node->size()) + " elements" : "no elements") + ")",
                          "index " + std::to_string(step.index));
      node = &(*node)[step.index];
      where += "[" + std::to_string(step.index) + "]";
    } else {
      if (node->is_null()) *node = json::object();
      if (!node->is_object()) throw_input_error("--grid", path, "a key of a mapping", "'" + where + "' = " + describe(*node));
      node = &(*node)[step.key];
      where += (where.empty() ? "" : ".") + step.key;
    }
    if (last && !node->is_null() && !node->is_number())
      throw_input_error("--grid", path, "a numeric key", describe(*node));
  }
  *node = value;
}

std::map<std::string, std::size_t> map_result::status_counts() const {
  std::map<std::string, std::size_t> counts;
  for (const auto& p : points) ++counts[p.status];
  return counts;
}

map_result run_map(const json& doc, const std::vector<grid_axis>& axes, const map_options& options) {
  if (axes.empty() || axes.size() > 2)
    throw_input_error("--grid", "--grid", "given once or twice (a 1-D or 2-D map)",
                      std::to_string(axes.size()) + " times");
  if (axes.size() == 2 && axes[0].key == axes[1].key)
    throw_input_error("--grid", axes[1].key, "a key not already swept", "'" + axes[1].key + "' twice");
  std::size_t total = 1;
  for (const auto& a : axes) {
    if (a.n < 2) throw_input_error("--grid", a.key, "N >= 2 points", static_cast<double>(a.n));
    total *= a.n;
  }
  if (total > 10'000'000) throw_input_error("--grid", axes.back().key, "at most 1e7 points in all", static_cast<double>(total));
  {
    json probe = doc;  // names a key path that cannot be swept before any solve
    for (const auto& a : axes) set_key_path(probe, a.key, a.lo);
  }

  map_result r;
  r.axes = axes;
  r.points.resize(total);
  const unsigned hw = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  r.threads = static_cast<unsigned>(std::min<std::size_t>(hw, total));
  const auto start = std::chrono::steady_clock::now();

  std::atomic<std::size_t> next{0}, done{0};
  std::mutex m;
  std::condition_variable finished;
  std::vector<std::thread> workers;
  for (unsigned t = 0; t < r.threads; ++t)
    workers.emplace_back([&] {
      for (std::size_t p; (p = next.fetch_add(1)) < total;) {
        r.points[p] = solve_point(doc, axes, p);
        if (done.fetch_add(1) + 1 == total) {
          const std::lock_guard lock(m);
          finished.notify_all();
        }
      }
    });
  {
    std::unique_lock lock(m);
    while (!finished.wait_for(lock, std::chrono::milliseconds(100), [&] { return done.load() == total; }))
      if (options.progress) options.progress(done.load(), total);
  }
  for (auto& w : workers) w.join();
  if (options.progress) options.progress(total, total);
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (std::all_of(r.points.begin(), r.points.end(), [](const map_point& p) { return p.status == "invalid_input"; }))
    throw input_error(r.points.front().field, "every point of the grid is invalid input; the first: " + r.points.front().message);

  // Columns in order of first appearance over the grid: deterministic, whatever the schedule.
  std::vector<std::string> columns = {"status", "message", "cost"};
  std::set<std::string> seen(columns.begin(), columns.end());
  for (const auto& p : r.points)
    for (const auto& [name, cell] : p.cells)
      if (seen.insert(name).second) columns.push_back(name);
  r.columns = std::move(columns);
  return r;
}

std::string map_csv(const map_result& r) {
  std::string out;
  for (std::size_t a = 0; a < r.axes.size(); ++a) {
    const std::string& key = r.axes[a].key;
    out += (a ? "," : "") + (key.find_first_of(",\"\n") == std::string::npos ? key : csv_quote(key));
  }
  for (const auto& c : r.columns) out += "," + c;
  out += "\n";
  std::map<std::string, std::size_t> slot;
  for (std::size_t c = 3; c < r.columns.size(); ++c) slot[r.columns[c]] = c;
  std::vector<const std::string*> row(r.columns.size());
  for (const auto& p : r.points) {
    for (std::size_t a = 0; a < p.at.size(); ++a) {
      if (a) out += ',';
      out += number_text(p.at[a]);  // appended piecewise: GCC 12 misreports "," + s as -Wrestrict
    }
    std::fill(row.begin(), row.end(), nullptr);
    for (const auto& [name, cell] : p.cells) row[slot.at(name)] = &cell;
    out.append(",").append(p.status).append(",").append(csv_quote(p.message)).append(",").append(number_text(p.cost));
    for (std::size_t c = 3; c < row.size(); ++c) {
      out += ',';
      if (row[c]) out += *row[c];
    }
    out += "\n";
  }
  return out;
}

json map_summary(const map_result& r) {
  json j;
  j["grid"] = json::array();
  for (const auto& a : r.axes) j["grid"].push_back({{"key", a.key}, {"lo", a.lo}, {"hi", a.hi}, {"n", a.n}});
  j["points"] = r.points.size();
  j["status_counts"] = json::object();
  for (const auto& [s, n] : r.status_counts()) j["status_counts"][s] = n;
  const map_point* lo = nullptr;
  const map_point* hi = nullptr;
  for (const auto& p : r.points) {
    if (!std::isfinite(p.cost)) continue;
    if (!lo || p.cost < lo->cost) lo = &p;
    if (!hi || p.cost > hi->cost) hi = &p;
  }
  auto at = [&](const map_point* p) {
    json o = json::object();
    for (std::size_t a = 0; a < r.axes.size(); ++a) o[r.axes[a].key] = p->at[a];
    return o;
  };
  j["cost_min"] = lo ? json(lo->cost) : json(nullptr);
  j["cost_min_at"] = lo ? at(lo) : json(nullptr);
  j["cost_max"] = hi ? json(hi->cost) : json(nullptr);
  j["cost_max_at"] = hi ? at(hi) : json(nullptr);
  j["wall_time"] = r.wall_time;
  j["threads"] = r.threads;
  return j;
}

std::string map_gnuplot_script(const map_result& r, const std::string& title) {
  // Mode categories sorted by name; solved points without a mode get "-", unsolved points the
  // last category, grey.
  std::set<std::string> names;
  for (const auto& p : r.points)
    if (std::isfinite(p.cost)) names.insert(p.mode.empty() ? "-" : p.mode);
  const std::vector<std::string> modes(names.begin(), names.end());
  std::map<std::string, std::size_t> mode_index;
  for (std::size_t k = 0; k < modes.size(); ++k) mode_index[modes[k]] = k;
  std::size_t unsolved = 0;
  for (const auto& p : r.points) unsolved += std::isfinite(p.cost) ? 0 : 1;
  std::vector<std::string> colours;
  for (std::size_t k = 0; k < modes.size(); ++k) colours.push_back(palette()[k % palette().size()]);
  auto category = [&](const map_point& p) -> double {
    if (!std::isfinite(p.cost)) return static_cast<double>(modes.size());
    return static_cast<double>(mode_index.at(p.mode.empty() ? "-" : p.mode));
  };
  double cmin = std::numeric_limits<double>::infinity(), cmax = -cmin;
  for (const auto& p : r.points)
    if (std::isfinite(p.cost)) cmin = std::min(cmin, p.cost), cmax = std::max(cmax, p.cost);

  std::ostringstream gp;
  gp.precision(17);
  gp << "# primer map: " << title << "\n# Generated by primer; run `gnuplot map.gp` in this folder to redraw map.png.\n"
     << "set terminal pngcairo size 1000,800 noenhanced font ',11'\nset output 'map.png'\n"
     << "set title " << gp_quote(title) << "\n";
  const auto& ax = r.axes[0];
  const std::string unsolved_label = std::to_string(unsolved) + " not solved";

  if (r.axes.size() == 1) {
    gp << "$data << EOD\n";
    for (const auto& p : r.points)
      gp << number_text(p.at[0]) << " " << (std::isfinite(p.cost) ? number_text(p.cost) : "NaN") << " " << category(p) << "\n";
    gp << "EOD\nset xlabel " << gp_quote(ax.key) << "\nset ylabel 'cost'\nset grid\nset key outside right\n"
       << "plot $data using 1:2 with lines lc rgb 'black' title 'cost'";
    for (std::size_t k = 0; k < modes.size(); ++k)
      gp << ", \\\n     $data using 1:($3 == " << k << " ? $2 : NaN) with points pt 7 ps 0.8 lc rgb '" << colours[k]
         << "' title " << gp_quote("mode " + modes[k]);
    if (unsolved) gp << ", \\\n     keyentry with points pt 7 lc rgb '#BBBBBB' title " << gp_quote(unsolved_label);
    gp << "\n";
    return gp.str();
  }

  const auto& ay = r.axes[1];
  const double dx = (ax.hi - ax.lo) / static_cast<double>(ax.n - 1);
  const double dy = (ay.hi - ay.lo) / static_cast<double>(ay.n - 1);
  // Matrices: row j = second key's index, column i = first key's index (point i * ny + j).
  auto matrix = [&](const char* name, auto value) {
    gp << "$" << name << " << EOD\n";
    for (std::size_t j = 0; j < ay.n; ++j) {
      for (std::size_t i = 0; i < ax.n; ++i) gp << (i ? " " : "") << value(r.points[i * ay.n + j]);
      gp << "\n";
    }
    gp << "EOD\n";
  };
  matrix("cost", [](const map_point& p) { return std::isfinite(p.cost) ? number_text(p.cost) : std::string("NaN"); });
  matrix("mode", [&](const map_point& p) { return number_text(category(p)); });
  gp << "X(i) = " << ax.lo << " + i * " << dx << "\nY(j) = " << ay.lo << " + j * " << dy << "\n";
  const double step = nice_step(cmin, cmax, 12);
  const bool contours = std::isfinite(cmin) && cmax > cmin;
  if (contours) {
    gp << "set contour base\nunset surface\nset view map\nset cntrparam levels incremental "
       << std::ceil(cmin / step) * step << ", " << step << ", " << cmax << "\nset table $contours\n"
       << "splot $cost matrix using (X($1)):(Y($2)):3 with lines\nunset table\nunset contour\n";
  }
  gp << "set palette maxcolors " << modes.size() + 1 << "\nset palette defined (";
  for (std::size_t k = 0; k < modes.size(); ++k) gp << k << " '" << colours[k] << "', ";
  gp << modes.size() << " '#BBBBBB')\nset cbrange [-0.5:" << modes.size() << ".5]\nunset colorbox\n"
     << "set xrange [" << std::min(ax.lo, ax.hi) - std::abs(dx) / 2 << ":" << std::max(ax.lo, ax.hi) + std::abs(dx) / 2 << "]\n"
     << "set yrange [" << std::min(ay.lo, ay.hi) - std::abs(dy) / 2 << ":" << std::max(ay.lo, ay.hi) + std::abs(dy) / 2 << "]\n"
     << "set xlabel " << gp_quote(ax.key) << "\nset ylabel " << gp_quote(ay.key) << "\nset size square\nset key outside right\n";
  // Each mode's label at the centroid of its points.
  for (std::size_t k = 0; k < modes.size(); ++k) {
    double sx = 0.0, sy = 0.0;
    std::size_t n = 0;
    for (const auto& p : r.points)
      if (std::isfinite(p.cost) && category(p) == static_cast<double>(k)) sx += p.at[0], sy += p.at[1], ++n;
    gp << "set label " << k + 1 << " " << gp_quote(modes[k]) << " at " << sx / n << "," << sy / n
       << " center front font ',14'\n";
  }
  gp << "plot $mode matrix using (X($1)):(Y($2)):3 with image notitle";
  if (contours)
    gp << ", \\\n     $contours using 1:2 with lines lc rgb 'black' lw 1 title "
       << gp_quote("cost, contours every " + number_text(step));
  for (std::size_t k = 0; k < modes.size(); ++k)
    gp << ", \\\n     keyentry with boxes fs solid fc rgb '" << colours[k] << "' title " << gp_quote("mode " + modes[k]);
  if (unsolved) gp << ", \\\n     keyentry with boxes fs solid fc rgb '#BBBBBB' title " << gp_quote(unsolved_label);
  gp << "\n";
  return gp.str();
}

map_files write_map_dir(const map_result& r, const std::filesystem::path& dir, const std::string& title,
                        const std::string& gnuplot) {
  namespace fs = std::filesystem;
  map_files files;
  files.dir = dir;
  write_folder_atomically(dir, [&](const fs::path& staging) {
    write_text_file(staging / "map.csv", map_csv(r));
    write_text_file(staging / "map.gp", map_gnuplot_script(r, title));
    json summary = map_summary(r);
    // gnuplot runs in the staging folder (a child process).
    const gnuplot_run g = run_gnuplot(staging, "map.gp", gnuplot);
    const int code = g.code;
    std::ostringstream text;
    text << g.messages;
    files.png = code == 0 && fs::exists(staging / "map.png");
    if (code == 127)
      files.warnings.push_back("gnuplot ('" + gnuplot + "') was not found, so map.png was not drawn; install it "
                               "(Debian: apt-get install gnuplot-nox) and run `gnuplot map.gp` in " + dir.string());
    else if (!files.png)
      files.warnings.push_back("gnuplot failed (exit " + std::to_string(code) + "), so map.png was not drawn: " +
                               text.str() + "(script: " + (dir / "map.gp").string() + ")");
    else {
      // Unsolved points are NaN in the cost matrix, which gnuplot notes on every contour pass.
      std::istringstream lines(text.str());
      for (std::string line; std::getline(lines, line);)
        if (!line.empty() && line.find("matrix contains missing or undefined values") == std::string::npos)
          files.warnings.push_back("gnuplot: " + line);
    }
    summary["png"] = files.png;
    summary["warnings"] = files.warnings;
    write_text_file(staging / "map.json", summary.dump(2) + "\n");
  });
  return files;
}

}  // namespace primer::io
