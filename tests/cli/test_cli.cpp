// End-to-end tests of the `magchain` program: each test runs the built binary
// (MAGCHAIN_BIN) through the shell, captures stdout and stderr separately, and checks
// the exit code, the messages and the files written.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "render/image.hpp"
#include "tests/support/files.hpp"
#include "tests/support/program.hpp"

#ifndef MAGCHAIN_BIN
#error "MAGCHAIN_BIN must name the magchain binary"
#endif

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The header of series.csv (series_header() in app/record/run_output.cpp).
const char* const kSeriesHeader =
    "t,step,field_angle,central_angle,chain_lag,end_lag,max_gap,min_gap,fragments,"
    "breakups,reattachments,substeps";

using Result = magchain::test::ProgramResult;
using magchain::test::describe;
const auto quote = magchain::test::shell_quote;

const auto read_file = magchain::test::slurp;

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  std::istringstream in(text);
  while (std::getline(in, cur, sep)) parts.push_back(cur);
  return parts;
}

std::vector<std::string> lines_of(const std::string& text) { return split(text, '\n'); }

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

double to_double(const std::string& cell) {
  std::size_t used = 0;
  const double x = std::stod(cell, &used);
  EXPECT_EQ(used, cell.size()) << "not a number: " << cell;
  return x;
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    names.insert(fs::relative(e.path(), dir).string());
  return names;
}

// Each test has its own folder: `cwd` is where the program runs (so its default output
// folder out/<name> lands there), `out` a folder for --out, logs are kept beside them.
class Cli : public testing::Test {
 protected:
  void SetUp() override {
    root_ = magchain::test::make_temp_dir("magchain_cli_");
    cwd_ = root_ / "cwd";
    fs::create_directories(cwd_);
  }
  void TearDown() override {
    std::error_code ec;
    if (!root_.empty()) fs::remove_all(root_, ec);
  }

  // Runs `magchain ARGS` in cwd_ (args are passed to the shell as they are).
  Result run(const std::string& args) {
    return magchain::test::run_shell(
        "cd " + quote(cwd_.string()) + " && " + quote(MAGCHAIN_BIN) + " " + args,
        root_ / "stderr.txt");
  }

  fs::path root_, cwd_;
};

using CliTheory = Cli;
using CliRun = Cli;
using CliBadInput = Cli;
using CliKeys = Cli;
using CliSweep = Cli;
using CliBug = Cli;

// The PNG at `path` is width x height pixels.
void expect_png_size(const fs::path& path, int width, int height) {
  const magchain::Image img = magchain::read_png(path.string());
  EXPECT_EQ(img.width, width) << path;
  EXPECT_EQ(img.height, height) << path;
}

nlohmann::json read_json(const fs::path& path) {
  try {
    return nlohmann::json::parse(read_file(path));
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << ": " << e.what();
    return nlohmann::json::object();
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// magchain theory
// ---------------------------------------------------------------------------------------------

TEST_F(CliTheory, CsvTable) {
  const Result r = run("theory --csv");
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(r.err, "");
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 20u) << r.out;
  EXPECT_EQ(lines[0], "N,eq21,eq27,eq33,eq34,eq35,eq36");
  enum { kN, k21, k27, k33, k34, k35, k36, kCols };
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto cells = split(lines[i], ',');
    ASSERT_EQ(cells.size(), static_cast<std::size_t>(kCols)) << lines[i];
    std::vector<double> row;
    for (const auto& c : cells) row.push_back(to_double(c));
    EXPECT_EQ(row[kN], static_cast<double>(i + 1)) << lines[i];
    for (int k = k21; k < kCols; ++k) {
      EXPECT_TRUE(std::isfinite(row[k])) << lines[i];
      if (k == k35 && row[kN] == 2) {
        EXPECT_EQ(row[k], 0.0) << "Eq. 35 has ln(N/2) = 0 at N = 2";
      } else {
        EXPECT_GT(row[k], 0.0) << "column " << k << ": " << lines[i];
      }
    }
    // Lubrication adds friction: Eq. 27 is below Eq. 21 at the same gap.
    EXPECT_LT(row[k27], row[k21]) << lines[i];
    rows.push_back(row);
  }
  // Longer chains break at lower frequencies. Eq. 35's ln(N/2) factor makes it rise from
  // 0 at N = 2 to its maximum at N = 4, so it decreases only from there on.
  for (std::size_t i = 1; i < rows.size(); ++i) {
    for (int k = k21; k < kCols; ++k) {
      if (k != k35 || rows[i][kN] > 4) {
        EXPECT_LT(rows[i][k], rows[i - 1][k]) << "column " << k << " at N = " << rows[i][kN];
      }
    }
  }
  EXPECT_LT(rows[0][k35], rows[1][k35]);
  EXPECT_LT(rows[1][k35], rows[2][k35]);
  // Values: the defaults are the paper's F0 = 1.63, eta = 0.2, a = 1, so x = mu0 M^2/eta =
  // 3 F0/(4 pi eta) and Eq. 36 = x (N - 1)/(12 N (N^2 + 3)) (hand formula, not the engine's);
  // Eq. 33 = x/(9 N^2).
  const double x = 3 * 1.63 / (4 * M_PI * 0.2);
  for (const auto& row : rows) {
    const double n = row[kN];
    EXPECT_NEAR(row[k36], x * (n - 1) / (12 * n * (n * n + 3)), 1e-9 * row[k36]) << n;
    EXPECT_NEAR(row[k33], x / (9 * n * n), 1e-9 * row[k33]) << n;
  }
}

// Past a gap of a, Eq. 27's near-contact lubrication term is zero and the table says so.
TEST_F(CliTheory, AWideGapSaysEq27HasNoLubricationThere) {
  const Result r = run("theory --csv --n-max 4 --set repulsion.F=3 --set repulsion.range=1");
  ASSERT_EQ(r.code, 0) << describe(r);
  for (const auto& line : lines_of(r.out)) {
    if (line.rfind("N,", 0) == 0) continue;
    const auto cells = split(line, ',');
    ASSERT_GE(cells.size(), 3u) << line;
    EXPECT_EQ(cells[1], cells[2]) << line;  // eq21 == eq27
  }
  const Result t = run("theory --n-max 4 --set repulsion.F=3 --set repulsion.range=1");
  ASSERT_EQ(t.code, 0) << describe(t);
  EXPECT_NE(t.out.find("Eq. 27 equals Eq. 21"), std::string::npos) << t.out;
}

// --plot draws every model's w_c(N) to a PNG of the asked size; a folder that does not
// exist, a size out of range or --plot-size alone are refused before anything is written.
TEST_F(CliTheory, PlotWritesAPngOfTheAskedSize) {
  const Result r = run("theory --plot w.png --plot-size 400x300 --n-max 12");
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_NE(r.err.find("plot: w.png"), std::string::npos) << r.err;
  expect_png_size(cwd_ / "w.png", 400, 300);
  const Result missing = run("theory --plot nowhere/w.png");
  EXPECT_EQ(missing.code, 2) << describe(missing);
  EXPECT_NE(missing.err.find("--plot nowhere/w.png: the folder nowhere does not exist"),
            std::string::npos)
      << missing.err;
  const Result tiny = run("theory --plot t.png --plot-size 10x10");
  EXPECT_EQ(tiny.code, 2) << describe(tiny);
  EXPECT_NE(tiny.err.find("--plot-size 10x10"), std::string::npos) << tiny.err;
  EXPECT_EQ(run("theory --plot-size 400x300").code, 2);
  EXPECT_FALSE(fs::exists(cwd_ / "t.png"));
  EXPECT_FALSE(fs::exists(cwd_ / "nowhere"));
}

TEST_F(CliTheory, TableMentionsTheEquilibriumGap) {
  const Result r = run("theory");
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(contains(r.out, "equilibrium gap")) << r.out;
  EXPECT_FALSE(contains(r.out, "Hz")) << "no physical table without units";
}

TEST_F(CliTheory, PhysicalTableWithUnits) {
  const Result r = run("theory --set units.B0=0.015");
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(contains(r.out, "equilibrium gap")) << r.out;
  EXPECT_TRUE(contains(r.out, "Physical units")) << r.out;
  EXPECT_TRUE(contains(r.out, "Hz")) << r.out;
}

TEST_F(CliTheory, BadInput) {
  const Result bad_key = run("theory --set units.B00=0.015");
  EXPECT_EQ(bad_key.code, 2) << describe(bad_key);
  EXPECT_TRUE(contains(bad_key.err, "--set units.B00: unknown key")) << bad_key.err;
  EXPECT_EQ(bad_key.out, "");
  const Result bad_range = run("theory --n-min 5 --n-max 3");
  EXPECT_EQ(bad_range.code, 2) << describe(bad_range);
  EXPECT_TRUE(contains(bad_range.err, "--n-min")) << bad_range.err;
}

// ---------------------------------------------------------------------------------------------
// magchain run
// ---------------------------------------------------------------------------------------------

TEST_F(CliRun, QuickBreaksAtItsCentre) {
  const fs::path out = root_ / "quick";
  const Result r = run("run quick --no-frames --out " + quote(out.string()) + " -q");
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(r.err, "") << "-q: nothing on stderr";

  const auto series = lines_of(read_file(out / "series.csv"));
  ASSERT_FALSE(series.empty());
  EXPECT_EQ(series[0], kSeriesHeader);
  EXPECT_GT(series.size(), 101u);
  const std::size_t columns = split(kSeriesHeader, ',').size();
  for (std::size_t i = 1; i < series.size(); ++i) {
    // Empty cells (NaN) may trail, so count separators.
    const auto commas =
        static_cast<std::size_t>(std::count(series[i].begin(), series[i].end(), ','));
    ASSERT_EQ(commas + 1, columns) << "row " << i << ": " << series[i];
  }

  const nlohmann::json j = read_json(out / "summary.json");
  for (const char* key : {"omega", "omega_c_eq27", "broke", "first_breakup_time",
                          "first_breakup_bond", "steps", "wall_seconds"})
    ASSERT_TRUE(j.contains(key)) << key << " missing in\n" << j.dump(2);
  ASSERT_TRUE(j["omega"].is_number());
  ASSERT_TRUE(j["omega_c_eq27"].is_number());
  EXPECT_NEAR(j["omega"].get<double>() / j["omega_c_eq27"].get<double>(), 1.6, 1e-12);
  ASSERT_TRUE(j["broke"].is_boolean());
  EXPECT_TRUE(j["broke"].get<bool>());
  ASSERT_TRUE(j["first_breakup_time"].is_number());
  EXPECT_GT(j["first_breakup_time"].get<double>(), 0.0);
  ASSERT_TRUE(j["first_breakup_bond"].is_number_integer());
  const int bond = j["first_breakup_bond"].get<int>();
  EXPECT_TRUE(bond == 3 || bond == 4) << "a central bond of 7 beads, got " << bond;
  ASSERT_TRUE(j["steps"].is_number_integer());
  EXPECT_GT(j["steps"].get<long long>(), 0);
  ASSERT_TRUE(j["wall_seconds"].is_number());
  EXPECT_GE(j["wall_seconds"].get<double>(), 0.0);
  // The effective scenario is kept beside the outputs.
  EXPECT_TRUE(contains(read_file(out / "scenario.toml"), "omega_ratio"));
}

TEST_F(CliRun, DefaultOutputFolderIsOutSlashName) {
  const Result r = run("run quick -q");
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(fs::exists(cwd_ / "out" / "quick" / "series.csv"));
  EXPECT_TRUE(fs::exists(cwd_ / "out" / "quick" / "summary.json"));
  // The quick scenario's [render] section: frames of the whole run (every 2nd sample).
  EXPECT_TRUE(fs::exists(cwd_ / "out" / "quick" / "frames" / "frame_000000.png"));
  EXPECT_TRUE(fs::exists(cwd_ / "out" / "quick" / "frames" / "frame_000203.png"));
}

TEST_F(CliRun, SlowFieldIsFollowed) {
  const fs::path out = root_ / "slow";
  const Result r =
      run("run quick --no-frames --set field.omega_ratio=0.4 --set time.rotations=3 --out " +
          quote(out.string()) + " -q");
  ASSERT_EQ(r.code, 0) << describe(r);
  const nlohmann::json j = read_json(out / "summary.json");
  ASSERT_TRUE(j.contains("broke")) << j.dump(2);
  EXPECT_FALSE(j["broke"].get<bool>());
  ASSERT_TRUE(j["steady_phase_lag"].is_number()) << j.dump(2);
  const double lag = j["steady_phase_lag"].get<double>();
  EXPECT_GT(lag, 0.0);
  EXPECT_LT(lag, kPi / 4);
  EXPECT_NEAR(j["omega"].get<double>() / j["omega_c_eq27"].get<double>(), 0.4, 1e-12);
}

TEST_F(CliRun, Deterministic) {
  const fs::path a = root_ / "a", b = root_ / "b";
  const Result ra = run("run quick --no-frames --out " + quote(a.string()) + " -q");
  const Result rb = run("run quick --no-frames --out " + quote(b.string()) + " -q");
  ASSERT_EQ(ra.code, 0) << describe(ra);
  ASSERT_EQ(rb.code, 0) << describe(rb);
  const std::string sa = read_file(a / "series.csv");
  ASSERT_FALSE(sa.empty());
  EXPECT_TRUE(sa == read_file(b / "series.csv")) << "series.csv differs between runs";
  EXPECT_EQ(read_file(a / "scenario.toml"), read_file(b / "scenario.toml"));
}

// ---------------------------------------------------------------------------------------------
// Bad input: exit code 2, a message naming the key, nothing written
// ---------------------------------------------------------------------------------------------

TEST_F(CliBadInput, UnknownKeyInSet) {
  const fs::path out = root_ / "o";
  const Result r =
      run("run quick --no-frames --set fluid.viscosty=0.5 --out " + quote(out.string()));
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err,
                       "--set fluid.viscosty: unknown key (did you mean "
                       "'fluid.viscosity'?)"))
      << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(listing(cwd_).empty());
}

// A dotted key 50 000 segments deep (100 KB) made toml++ recurse until the stack ran out
// (exit 139, no message); it is refused before parsing, naming the line.
TEST_F(CliBadInput, DeepDottedKeyIsRefusedNotACrash) {
  std::string key = "x";
  for (int i = 1; i < 50000; ++i) key += ".x";
  const fs::path file = root_ / "deep.toml";
  write_file(file, "name = \"deep\"\n" + key + " = 1\n");
  const std::string expected =
      file.string() + ":2: a dotted key or table header of more than 64 segments";
  for (const std::string cmd : {"run", "theory"}) {
    const fs::path out = root_ / ("o_" + cmd);
    const Result r = run(cmd + " " + quote(file.string()) +
                         (cmd == "run" ? " --no-frames --out " + quote(out.string()) : ""));
    EXPECT_EQ(r.code, 2) << cmd << ": " << describe(r);
    EXPECT_TRUE(contains(r.err, expected)) << cmd << ": " << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  write_file(file, "name = \"deep\"\n[" + key + "]\n");
  const Result r = run("theory " + quote(file.string()));
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, expected)) << r.err;
}

// A bad value in the file was hidden when an option or --set replaced it.
TEST_F(CliBadInput, BadFileValueUnderAnOverrideIsRefused) {
  const fs::path file = root_ / "bad.toml";
  const fs::path out = root_ / "o";
  write_file(file, "[field]\nomega_ratio = 1.6\n[time]\nrotations = 0.01\n[render]\nmovie = inf\n");
  Result r = run("run " + quote(file.string()) + " --no-frames --out " + quote(out.string()));
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, file.string() + ":6:9: render.movie: expected a boolean")) << r.err;
  EXPECT_FALSE(fs::exists(out));
  write_file(file, "[field]\nomega_ratio = 1.6\n[time]\nduration = nan\n");
  r = run("run " + quote(file.string()) + " --no-frames --set time.duration=0.01 --out " +
          quote(out.string()));
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, file.string() + ":4:12: time.duration: must be in")) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliBadInput, NegativeViscosity) {
  const fs::path out = root_ / "o";
  const Result r =
      run("run quick --no-frames --set fluid.viscosity=-0.2 --out " + quote(out.string()));
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "--set fluid.viscosity: must be in (0, 1e+12], got -0.2")) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(listing(cwd_).empty());
}

TEST_F(CliBadInput, NegativeViscosityInTheFile) {
  const fs::path file = root_ / "thick.toml";
  write_file(file, "[fluid]\nviscosity = -0.2\n[field]\nomega_ratio = 1\n[time]\nrotations = 1\n");
  const Result r = run("run " + quote(file.string()));
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, file.string() + ":2:13: fluid.viscosity: must be in")) << r.err;
  EXPECT_TRUE(listing(cwd_).empty());
}

TEST_F(CliBadInput, TomlSyntaxError) {
  const fs::path file = root_ / "broken.toml";
  write_file(file, "name = \"broken\"\n[beads\ncount = 3\n");
  const fs::path out = root_ / "o";
  const Result r = run("run " + quote(file.string()) + " --out " + quote(out.string()));
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, file.string() + ":2:")) << r.err;
  EXPECT_TRUE(contains(r.err, "TOML syntax error")) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(listing(cwd_).empty());
}

TEST_F(CliBadInput, NonexistentScenarioFile) {
  const fs::path file = root_ / "missing.toml";
  const Result r = run("run " + quote(file.string()));
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, file.string() + ": no such scenario file")) << r.err;
  EXPECT_TRUE(listing(cwd_).empty());
  const Result by_name = run("run no_such_scenario_name");
  EXPECT_EQ(by_name.code, 2) << describe(by_name);
  EXPECT_TRUE(contains(by_name.err, "no_such_scenario_name: no such scenario file")) << by_name.err;
}

TEST_F(CliBadInput, OutBelowARegularFile) {
  const fs::path file = root_ / "plain";
  write_file(file, "not a folder\n");
  const fs::path out = file / "sub";
  const Result r = run("run quick --no-frames --out " + quote(out.string()) + " -q");
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "--out " + out.string() + ": cannot create the folder")) << r.err;
  EXPECT_EQ(read_file(file), "not a folder\n");
  // --out naming the regular file itself.
  const Result same = run("run quick --no-frames --out " + quote(file.string()) + " -q");
  EXPECT_EQ(same.code, 2) << describe(same);
  EXPECT_TRUE(contains(same.err, "--out " + file.string())) << same.err;
  EXPECT_EQ(read_file(file), "not a folder\n");
  EXPECT_TRUE(listing(cwd_).empty());
}

TEST_F(CliBadInput, SweepBadRange) {
  const Result r = run("sweep quick --n 5..3");
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "--n 5..3")) << r.err;
  EXPECT_EQ(r.out, "");
  for (const char* bad : {"1..3", "x", "4..", "..4", "4..5x"}) {
    const Result rb = run(std::string("sweep quick --n ") + quote(bad));
    EXPECT_EQ(rb.code, 2) << bad << "\n" << describe(rb);
    EXPECT_TRUE(contains(rb.err, std::string("--n ") + bad)) << rb.err;
  }
}

TEST_F(CliBadInput, UnknownOptionOrMissingScenario) {
  const Result no_cmd = run("");
  EXPECT_EQ(no_cmd.code, 2) << describe(no_cmd);
  const Result no_scenario = run("run");
  EXPECT_EQ(no_scenario.code, 2) << describe(no_scenario);
  const Result unknown = run("run quick --frobnicate");
  EXPECT_EQ(unknown.code, 2) << describe(unknown);
  const Result unknown_cmd = run("frobnicate quick");
  EXPECT_EQ(unknown_cmd.code, 2) << describe(unknown_cmd);
  EXPECT_TRUE(contains(unknown_cmd.err,
                       "unknown subcommand \"frobnicate\" (one of run, theory, sweep, serve, live, "
                       "step, play, chart, keys)"))
      << unknown_cmd.err;
  const Result both = run("run quick --resume elsewhere/run.mcs");
  EXPECT_EQ(both.code, 2) << describe(both);
  EXPECT_TRUE(contains(both.err, "give a SCENARIO or --resume STREAM|CHECKPOINT, not both"))
      << both.err;
  // Each refusal names the option the user typed, in a line (no 309-digit bound).
  const std::pair<const char*, const char*> refused[] = {
      {"run quick -q --frame-every -1", "--frame-every: Value -1 not in range 1 to 1000000000"},
      {"run quick -q --out ''", "--out: an empty path"},
      {"run quick -q --frames --no-frames", "--frames excludes --no-frames"},
      {"run quick -q --movie --no-frames", "--movie excludes --no-frames"},
      {"play some.mcs --frame -1", "--frame: must be >= 0, got -1"},
      {"play some.mcs --follow --timeout 0", "--timeout: must be > 0, got 0"},
      {"sweep quick --hi -2", "--hi: must be > 0, got -2"},
      {"run quick -q --set time.dt=1e12", "error: --set time.dt: too large to follow the field"}};
  // A default folder that cannot be made is named as such, not as an --out never given.
  const Result long_name = run("run quick -q --set name=" + std::string(300, 'x'));
  EXPECT_EQ(long_name.code, 2) << describe(long_name);
  EXPECT_TRUE(contains(long_name.err, "error: the output folder out/xxx")) << long_name.err;
  EXPECT_TRUE(
      contains(long_name.err,
               "(out/ and the scenario's name; --out gives another): cannot create the folder"))
      << long_name.err;
  for (const auto& [command, message] : refused) {
    const Result r = run(command);
    EXPECT_EQ(r.code, 2) << command << "\n" << describe(r);
    EXPECT_TRUE(contains(r.err, message)) << command << ": " << r.err;
    EXPECT_LT(r.err.size(), 200u) << command << ": " << r.err;
  }
  // NaN is the options' "not given": given, it is refused rather than ignored.
  for (const char* nan_option : {"--slab nan", "--color-max NaN"}) {
    const Result r = run(std::string("run quick -q ") + nan_option);
    EXPECT_EQ(r.code, 2) << nan_option << "\n" << describe(r);
    EXPECT_TRUE(contains(r.err, "not a number")) << r.err;
  }
  EXPECT_TRUE(listing(cwd_).empty());
}

TEST_F(CliBadInput, EarlierOutputsAreKept) {
  const fs::path out = root_ / "keep";
  const Result good = run("run quick --no-frames --out " + quote(out.string()) + " -q");
  ASSERT_EQ(good.code, 0) << describe(good);
  const std::set<std::string> files = listing(out);
  const std::string series = read_file(out / "series.csv");
  const std::string summary = read_file(out / "summary.json");
  const std::string scenario = read_file(out / "scenario.toml");
  ASSERT_FALSE(series.empty());
  ASSERT_FALSE(summary.empty());

  for (const char* bad : {"--set fluid.viscosity=-1", "--set fluid.viscosty=1", "--set novalue",
                          "--set time.dt=1e9"}) {
    const Result r = run("run quick --no-frames --out " + quote(out.string()) + " -q " + bad);
    EXPECT_EQ(r.code, 2) << bad << "\n" << describe(r);
    EXPECT_TRUE(read_file(out / "series.csv") == series) << bad << ": series.csv changed";
    EXPECT_TRUE(read_file(out / "summary.json") == summary) << bad << ": summary.json changed";
    EXPECT_TRUE(read_file(out / "scenario.toml") == scenario) << bad << ": scenario.toml changed";
    EXPECT_EQ(listing(out), files) << bad;
  }
}

// ---------------------------------------------------------------------------------------------
// magchain keys
// ---------------------------------------------------------------------------------------------

TEST_F(CliKeys, ListsEveryKey) {
  const Result r = run("keys");
  ASSERT_EQ(r.code, 0) << describe(r);
  std::set<std::string> keys;
  std::set<std::size_t> type_columns;  // where the type starts, after the key's padding
  for (const auto& line : lines_of(r.out))
    if (!line.empty() && line[0] != ' ' && line.find(' ') != std::string::npos &&
        line.find("Exactly one") != 0) {
      keys.insert(line.substr(0, line.find(' ')));
      type_columns.insert(line.find_first_not_of(' ', line.find(' ')));
    }
  EXPECT_EQ(type_columns.size(), 1u) << "the columns line up, the longest key's included\n"
                                     << r.out;
  for (const char* key :
       {"name", "beads.count", "beads.positions", "fluid.model", "fluid.viscosity", "field.omega",
        "field.omega_ratio", "lubrication.min_gap", "lubrication.cutoff", "time.rotations",
        "time.duration", "units.B0"})
    EXPECT_EQ(keys.count(key), 1u) << key << " not listed in\n" << r.out;
  EXPECT_TRUE(contains(r.out, "(0, 1e+12]")) << "ranges are listed";
}

// ---------------------------------------------------------------------------------------------
// magchain sweep
// ---------------------------------------------------------------------------------------------

TEST_F(CliSweep, SingleBeadCount) {
  const Result r = run("sweep quick --n 5 --tol 0.05 --rotations 3 --csv");
  ASSERT_EQ(r.code, 0) << describe(r);
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 2u) << r.out;
  EXPECT_EQ(lines[0].rfind("N,wc_sim,wc_eq27", 0), 0u) << lines[0];
  const auto cells = split(lines[1], ',');
  ASSERT_GE(cells.size(), 3u) << lines[1];
  EXPECT_EQ(cells[0], "5");
  const double ratio = to_double(cells[1]) / to_double(cells[2]);
  EXPECT_GT(ratio, 0.5) << lines[1];
  EXPECT_LT(ratio, 2.0) << lines[1];
  EXPECT_TRUE(listing(cwd_).empty()) << "a sweep writes no files";
  // Each trial is reported on stderr as it ends; the bracket's ends are trials that
  // followed (lo) and broke (hi).
  ASSERT_GE(cells.size(), 7u) << lines[1];
  const auto reports = lines_of(r.err);
  ASSERT_EQ(reports.size(), static_cast<std::size_t>(std::stoi(cells[6]))) << r.err;
  for (std::size_t k = 0; k < reports.size(); ++k) {
    const std::string head =
        "sweep: N = 5, trial " + std::to_string(k + 1) + ": omega/w_c(Eq. 27) = ";
    EXPECT_EQ(reports[k].rfind(head, 0), 0u) << reports[k];
  }
  EXPECT_TRUE(contains(r.err, "= " + cells[4] + " follows (")) << r.err;
  EXPECT_TRUE(contains(r.err, "= " + cells[5] + " breaks (")) << r.err;
}

// --plot draws the simulated w_c(N) with its brackets over Eq. 27; a bad --plot is refused
// before the sweep starts.
TEST_F(CliSweep, PlotWritesTheSweepAfterItsTable) {
  const Result r =
      run("sweep quick --n 4..5 --tol 0.1 --rotations 2 --plot s.png --plot-size 320x240");
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(lines_of(r.out).size(), 4u) << r.out;  // the header line, the columns, N = 4 and 5
  expect_png_size(cwd_ / "s.png", 320, 240);
  const Result bad = run("sweep quick --n 4..11 --plot s.png/");
  EXPECT_EQ(bad.code, 2) << describe(bad);
  EXPECT_NE(bad.err.find("names a folder"), std::string::npos) << bad.err;
  EXPECT_EQ(bad.out, "") << "refused before the sweep";
}

// ---------------------------------------------------------------------------------------------
// Bugs found while writing these tests (they fail until the program is fixed)
// ---------------------------------------------------------------------------------------------

// Regression (fixed): app/scenario/scenario_loader.cpp, resolve_scenario_path: `fs::exists(name)`
// also accepts a folder, so after `magchain run quick --out quick` (or with any folder named like a
// scenario in the working directory) `magchain run quick` reads the folder as an empty
// scenario and fails with "quick: give one of field.omega or field.omega_ratio".
TEST_F(CliBug, ScenarioNameIsNotShadowedByAFolder) {
  fs::create_directories(cwd_ / "quick");
  const Result r = run("run quick --no-frames --out " + quote((root_ / "o").string()) + " -q");
  EXPECT_EQ(r.code, 0) << describe(r);
}

// Regression (fixed): app/main.cpp: --set is a vector option that takes several values per
// occurrence, so `magchain run --set key=value quick` swallows the scenario as a second --set value
// and fails with "scenario is required".
TEST_F(CliBug, SetBeforeTheScenario) {
  const fs::path out = root_ / "o";
  const Result r =
      run("run --set time.rotations=1 quick --no-frames --out " + quote(out.string()) + " -q");
  EXPECT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

TEST_F(CliRun, BondsFileFollowsTheChainAndIsEmptyWhileBroken) {
  const Result r = run("run quick --no-frames --out out_b -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = lines_of(read_file(cwd_ / "out_b" / "bonds.csv"));
  ASSERT_GT(rows.size(), 100u);
  EXPECT_EQ(rows[0], "t,lag_1,lag_2,lag_3,lag_4,lag_5,lag_6,gap_1,gap_2,gap_3,gap_4,gap_5,gap_6");
  const auto series = lines_of(read_file(cwd_ / "out_b" / "series.csv"));
  ASSERT_EQ(series.size(), rows.size());
  int broken_rows = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto cells = split(rows[i], ',');
    const auto s = split(series[i], ',');
    const bool intact = s[8] == "1";  // fragments
    if (!intact) ++broken_rows;
    // 13 columns; trailing empty cells are dropped by split, so compare the first lag.
    EXPECT_EQ(intact, cells.size() > 1 && !cells[1].empty()) << rows[i];
  }
  EXPECT_GT(broken_rows, 0);
}

TEST_F(CliTheory, OdeOfTheStraightChainReachesTheSteadyLagOfEq20) {
  const Result r = run("theory fig3_0.4w --ode ode.csv");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = lines_of(read_file(cwd_ / "ode.csv"));
  ASSERT_GT(rows.size(), 100u);
  EXPECT_EQ(rows[0], "t,psi,chi,lag");
  const double lag = to_double(split(rows.back(), ',')[3]);
  EXPECT_NEAR(lag, 0.5 * std::asin(0.4), 1e-6);  // Eq. 20 at omega = 0.4 w_c
  EXPECT_EQ(run("theory fig3_0.4w --ode /nonexistent/dir/ode.csv").code, 2);
}

TEST_F(CliRun, FluidOnlySphRunWritesTheFluidSeries) {
  const Result r = run("run sph_rest --set time.duration=0.5 --out o -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = lines_of(read_file(cwd_ / "o" / "series.csv"));
  ASSERT_GE(rows.size(), 3u);
  EXPECT_EQ(rows[0],
            "t,step,kinetic_energy,max_speed,density_error_max,density_error_rms,"
            "momentum_x,momentum_y,momentum_z");
  const auto last = split(rows.back(), ',');
  EXPECT_LT(to_double(last[3]), 1e-6 * 2.0);  // at rest: max speed below 1e-6 cs
  const auto j = nlohmann::json::parse(read_file(cwd_ / "o" / "summary.json"));
  EXPECT_EQ(j["model"], "sph");
  EXPECT_EQ(j["fluid"]["particles"], 1728);
  EXPECT_FALSE(fs::exists(cwd_ / "o" / "bonds.csv"));
}

TEST_F(CliBadInput, SphSetUpsAreRefusedNamingTheKey) {
  Result r = run("run sph_rest --set box.lx=2 -q");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "fluid.dx: gives fewer than 3 cells across box.lx")) << r.err;
  r = run("run sph_taylor_green --set flow.velocity=0.5 -q");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "fluid.sound_speed: too low for this flow")) << r.err;
  r = run("run sph_rest --set time.dt=1 -q");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "time.dt: unstable")) << r.err;
}

// The stream was closed with its index (play --info says so).
void stream_is_closed(const fs::path& stream) {
  const std::string cmd = quote(MAGCHAIN_BIN) + " play " + quote(stream.string()) + " --info 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char chunk[4096];
  for (std::size_t n; (n = fread(chunk, 1, sizeof chunk, pipe)) > 0;) out.append(chunk, n);
  EXPECT_EQ(pclose(pipe), 0) << out;
  EXPECT_TRUE(contains(out, "closed (seek index present)")) << out;
}

// SIGINT (Ctrl-C) or SIGTERM (kill, a batch system's limit) into a run that would take
// minutes, once its series has more than 10 rows (however long a loaded machine takes to
// get there, up to a minute): exit 128 + the signal's number, series, summary and stream
// closed.
void expect_signal_ends_the_run_cleanly(const fs::path& cwd, const char* signal, int exit_code) {
  const std::string script =
      "cd " + quote(cwd.string()) + " && { " + quote(MAGCHAIN_BIN) +
      " run fig3_0.4w --set time.rotations=500 --no-frames --out o -q >/dev/null 2>&1 & } && "
      "for i in $(seq 600); do [ -f o/series.csv ] && [ $(wc -l <o/series.csv) -gt 11 ] && "
      "break; sleep 0.1; done; kill -s " +
      std::string(signal) + " %1; wait %1; echo $? >rc.txt";
  ASSERT_EQ(std::system(("bash -c " + quote(script)).c_str()), 0) << signal;
  EXPECT_EQ(read_file(cwd / "rc.txt"), std::to_string(exit_code) + "\n") << signal;
  const auto j = nlohmann::json::parse(read_file(cwd / "o" / "summary.json"));
  EXPECT_TRUE(j["interrupted"].get<bool>()) << signal;
  EXPECT_FALSE(j["completed"].get<bool>()) << signal;
  const auto rows = lines_of(read_file(cwd / "o" / "series.csv"));
  EXPECT_GT(rows.size(), 10u) << signal;
  // The last row is whole (the writer flushed complete lines; its last cell, substeps, is
  // never empty).
  EXPECT_EQ(split(rows.back(), ',').size(), split(rows[0], ',').size()) << signal;
  stream_is_closed(cwd / "o" / "run.mcs");
}

TEST_F(CliRun, InterruptKeepsTheOutputsAndSaysSo) {
  expect_signal_ends_the_run_cleanly(cwd_, "INT", 130);
}

TEST_F(CliRun, TerminateKeepsTheOutputsAndSaysSo) {
  expect_signal_ends_the_run_cleanly(cwd_, "TERM", 143);
}

TEST_F(CliRun, SphChainRunWritesTheChainSeriesAndTheFluidSummary) {
  const Result r =
      run("run sph_fig3_3.2w --set beads.count=3 --set box.lx=12 --set box.ly=6 "
          "--set box.lz=12 --set time.rotations=0.02 --no-frames --out o -q");
  ASSERT_EQ(r.code, 0) << describe(r);
  const auto rows = lines_of(read_file(cwd_ / "o" / "series.csv"));
  ASSERT_GE(rows.size(), 3u);
  EXPECT_EQ(rows[0].rfind("t,step,field_angle,central_angle,chain_lag", 0), 0u) << rows[0];
  EXPECT_TRUE(fs::exists(cwd_ / "o" / "bonds.csv"));
  const auto j = nlohmann::json::parse(read_file(cwd_ / "o" / "summary.json"));
  EXPECT_EQ(j["model"], "sph");
  EXPECT_EQ(j["N"], 3);
  // 24 x 12 x 24 lattice sites less the beads' particles.
  EXPECT_LT(j["fluid"]["particles"].get<int>(), 24 * 12 * 24);
  EXPECT_GT(j["fluid"]["particles"].get<int>(), 24 * 12 * 24 - 3 * 40);
  EXPECT_TRUE(j["completed"].get<bool>());
}

// ---------------------------------------------------------------------------------------------
// Output folders: one writer at a time, refusals cut nothing, write errors are errors
// ---------------------------------------------------------------------------------------------

// A run or resume into a folder that another run is writing is refused before it
// touches a file (the folder's flock, app/run/output_folder.cpp); the first run is not disturbed.
TEST_F(CliBadInput, ASecondRunIntoABusyFolderIsRefused) {
  const std::string bin = quote(MAGCHAIN_BIN);
  const std::string script =
      "cd " + quote(cwd_.string()) + " && { " + bin +
      " run fig3_0.4w --set time.rotations=500 --no-frames --out o -q >first.txt 2>&1 & } && "
      "for i in $(seq 600); do [ -s o/series.csv ] && break; sleep 0.1; done; " +
      bin + " run quick --no-frames --out o -q >second.txt 2>&1; echo $? >second_rc.txt; " + bin +
      " run --resume o/run.mcs -q >third.txt 2>&1; echo $? >third_rc.txt; "
      "kill -INT %1; wait %1; echo $? >first_rc.txt";
  ASSERT_EQ(std::system(("bash -c " + quote(script)).c_str()), 0);
  EXPECT_EQ(read_file(cwd_ / "second_rc.txt"), "2\n") << read_file(cwd_ / "second.txt");
  EXPECT_TRUE(
      contains(read_file(cwd_ / "second.txt"), "another magchain run is writing into this folder"))
      << read_file(cwd_ / "second.txt");
  EXPECT_EQ(read_file(cwd_ / "third_rc.txt"), "2\n") << read_file(cwd_ / "third.txt");
  EXPECT_EQ(read_file(cwd_ / "first_rc.txt"), "130\n") << read_file(cwd_ / "first.txt");
  // The first run's outputs are its own: its scenario, and a stream that plays to the end.
  EXPECT_TRUE(contains(read_file(cwd_ / "o" / "scenario.toml"), "rotations = 500"));
  const Result info = run("play o/run.mcs --info");
  EXPECT_EQ(info.code, 0) << describe(info);
  EXPECT_FALSE(contains(info.err, "corrupt")) << info.err;
}

// A resume in place that is refused (the series is short of the checkpoint, or the
// run would end before it) leaves the stream and the series as they were.
TEST_F(CliBadInput, ARefusedResumeCutsNothing) {
  const Result good = run("run quick --no-frames --set time.dt=0.25 --out o -q");
  ASSERT_EQ(good.code, 0) << describe(good);
  const std::string stream = read_file(cwd_ / "o" / "run.mcs");
  const std::string bonds = read_file(cwd_ / "o" / "bonds.csv");
  const auto rows = lines_of(read_file(cwd_ / "o" / "series.csv"));
  ASSERT_GT(rows.size(), 20u);
  std::string short_series;
  for (std::size_t k = 0; k < 11; ++k) short_series += rows[k] + "\n";
  const std::string series = read_file(cwd_ / "o" / "series.csv");

  const Result past = run("run --resume o/run.mcs --set time.rotations=0.5 -q");
  EXPECT_EQ(past.code, 2) << describe(past);
  EXPECT_TRUE(contains(past.err, "past the run's end")) << past.err;
  EXPECT_TRUE(read_file(cwd_ / "o" / "series.csv") == series);

  write_file(cwd_ / "o" / "series.csv", short_series);
  const Result cut = run("run --resume o/run.mcs -q");
  EXPECT_EQ(cut.code, 2) << describe(cut);
  EXPECT_TRUE(contains(cut.err, "series.csv: has 10 complete rows")) << cut.err;
  EXPECT_TRUE(read_file(cwd_ / "o" / "run.mcs") == stream) << "the stream was cut";
  EXPECT_TRUE(read_file(cwd_ / "o" / "bonds.csv") == bonds) << "bonds.csv was cut";
  EXPECT_TRUE(read_file(cwd_ / "o" / "series.csv") == short_series);
}

// A closed stream's index lists its frames without checking them; a resume in place
// keeps the frames before its checkpoint, so it reads them back first and refuses to
// keep a corrupt one (it used to exit 0 and leave it there). Into a new folder, whose
// stream starts at the checkpoint, the same resume goes on.
TEST_F(CliBadInput, AResumeInPlaceRefusesToKeepACorruptFrame) {
  const Result good = run("run quick --no-frames --set time.dt=0.25 --out o -q");
  ASSERT_EQ(good.code, 0) << describe(good);
  std::string stream = read_file(cwd_ / "o" / "run.mcs");
  stream[stream.size() / 5] =
      static_cast<char>(stream[stream.size() / 5] ^ 0x10);  // long before the last checkpoint
  write_file(cwd_ / "o" / "run.mcs", stream);
  const Result r = run("run --resume o/run.mcs -q");
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "is corrupt")) << r.err;
  EXPECT_TRUE(contains(r.err, "resuming in place would keep it")) << r.err;
  EXPECT_TRUE(read_file(cwd_ / "o" / "run.mcs") == stream) << "the stream was changed";
  const Result elsewhere = run("run --resume o/run.mcs --out p -q");
  EXPECT_EQ(elsewhere.code, 0) << describe(elsewhere);
}

// A write that fails (a full disk) on a series file, the standard output or --ode: exit 1
// and the file named, never a report of success nor std::terminate. For files the failing
// write comes from a file-size limit (ulimit -f, SIGXFSZ ignored: a write past it fails
// with EFBIG); /dev/full itself is a device, which output paths refuse by name
// (test_output_targets.cpp), so it stands in only for the standard output.
TEST_F(CliBadInput, WriteErrorsAreReportedNamingTheFile) {
  const fs::path err = root_ / "limited.txt";
  auto limited = [&](const std::string& args) {
    const std::string cmd =
        "cd " + quote(cwd_.string()) + " && bash -c " +
        quote("trap '' XFSZ; ulimit -f 8; exec " + quote(MAGCHAIN_BIN) + " " + args) +
        " >/dev/null 2>" + quote(err.string());
    const int status = std::system(cmd.c_str());
    return Result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, "", read_file(err)};
  };
  // Without a stream, the series and the bonds are the files that grow past 8 KiB.
  const Result r =
      limited("run quick --no-frames --set time.rotations=2 --set output.stream=false -q --out o");
  EXPECT_EQ(r.code, 1) << describe(r);
  EXPECT_TRUE(contains(r.err, "series.csv: cannot write") ||
              contains(r.err, "bonds.csv: cannot write"))
      << r.err;
  const Result keys = run("keys >/dev/full");
  EXPECT_EQ(keys.code, 1) << describe(keys);
  EXPECT_TRUE(contains(keys.err, "cannot write the standard output: No space left on device"))
      << keys.err;
  const Result ode = limited("theory quick --ode ode.csv");
  EXPECT_EQ(ode.code, 1) << describe(ode);
  EXPECT_TRUE(contains(ode.err, "--ode ode.csv: cannot write")) << ode.err;
}

// A scenario whose memory cannot fit is refused before anything is allocated, naming the
// key and the estimate (it used to end in std::bad_alloc after a long wait). The bound
// here is an address-space limit of 4 GB (ulimit -v), under which the 14.4 GB of a
// 10,000-bead chain's dense matrices cannot be had on any machine.
TEST_F(CliBadInput, AScenarioThatCannotFitInMemoryIsRefusedNamingTheKey) {
  const fs::path err = root_ / "limited.txt";
  auto limited = [&](const std::string& args) {
    const std::string cmd = "cd " + quote(cwd_.string()) + " && timeout -s KILL 30 bash -c " +
                            quote("ulimit -v 4000000; exec " + quote(MAGCHAIN_BIN) + " " + args) +
                            " >/dev/null 2>" + quote(err.string());
    const int status = std::system(cmd.c_str());
    return Result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, "", read_file(err)};
  };
  if (limited("keys").code != 0)
    GTEST_SKIP() << "the program does not start under ulimit -v (a sanitizer build)";
  const Result r = limited("run quick --no-frames -q --out o --set beads.count=10000");
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(
      contains(r.err, "beads.count: the stokes model would need about 14.4 GB (144 N^2 bytes"))
      << r.err;
  EXPECT_TRUE(contains(r.err, "more than the address-space limit (ulimit -v) (4.1 GB)")) << r.err;
  const Result step = limited("step quick -q --set beads.count=10000");
  EXPECT_EQ(step.code, 2) << describe(step);
  EXPECT_TRUE(contains(step.err, "beads.count: the stokes model would need about 14.4 GB"))
      << step.err;
}

// A folder where the run writes a file is found before the run, not at its end.
TEST_F(CliBadInput, AFolderInPlaceOfAnOutputFileIsRefusedUpFront) {
  fs::create_directories(cwd_ / "o" / "summary.json");
  const Result r = run("run quick --no-frames --out o -q");
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "summary.json is a folder, where the run writes a file")) << r.err;
  EXPECT_FALSE(fs::exists(cwd_ / "o" / "series.csv"));
}

// A new run into a folder with an earlier run's outputs removes the ones it will not
// write again (here the earlier stream), so the folder never mixes two runs.
TEST_F(CliRun, ARerunLeavesNoOutputsOfTheEarlierRun) {
  ASSERT_EQ(run("run quick --no-frames --out o -q").code, 0);
  ASSERT_TRUE(fs::exists(cwd_ / "o" / "run.mcs"));
  const Result r = run("run quick --no-frames --set output.stream=false --out o -q");
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_FALSE(fs::exists(cwd_ / "o" / "run.mcs"));
  EXPECT_TRUE(fs::exists(cwd_ / "o" / "summary.json"));
}

// Bytes that are not UTF-8 in a `step` command: a JSON error reply (the bytes as
// U+FFFD), and the session goes on to its next command.
TEST_F(CliRun, StepSessionSurvivesCommandsThatAreNotUtf8) {
  write_file(cwd_ / "cmds.txt", "frob\xff\xfe\nstatus\nquit\n");
  const Result s = run("step quick -q < cmds.txt");
  EXPECT_EQ(s.code, 0) << describe(s);
  const auto replies = lines_of(s.out);
  ASSERT_EQ(replies.size(), 3u) << s.out;
  const auto first = nlohmann::json::parse(replies[0]);
  EXPECT_FALSE(first["ok"].get<bool>());
  EXPECT_TRUE(nlohmann::json::parse(replies[1])["ok"].get<bool>()) << replies[1];
}

// `chart` draws the series of a CSV (lines, points with error bars) at the asked size, and
// refuses a malformed file naming its line, before writing anything.
TEST_F(Cli, ChartDrawsACsvsSeriesAndNamesTheLineOfABadRow) {
  write_file(cwd_ / "c.csv",
             "# a comment\n"
             "series,style,x,y,y_low,y_high\n"
             "Eq. 27,line,4,0.01,,\n"
             "Eq. 27,line,5,0.008,,\n"
             "model,points,4,0.012,0.011,0.013\n"
             "model,points,5,0.009,0.0085,0.0095\n");
  const Result r = run("chart c.csv --plot c.png --plot-size 400x300 --log-y --integer-x");
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_NE(r.err.find("chart: c.png (2 series, 4 points, 400x300)"), std::string::npos) << r.err;
  expect_png_size(cwd_ / "c.png", 400, 300);
  const std::pair<const char*, const char*> bad[] = {
      {"series,style,x,y\n", "bad.csv:1: expected the header"},
      {"series,style,x,y,y_low,y_high\nA,line,4,0.1,,\nA,dots,5,0.1,,\n",
       "bad.csv:3: style \"dots\""},
      {"series,style,x,y,y_low,y_high\nA,line,four,0.1,,\n", "bad.csv:2: x \"four\""},
      {"series,style,x,y,y_low,y_high\nA,points,4,0.1,0.09,\n", "bad.csv:2: y_low and y_high"},
      {"series,style,x,y,y_low,y_high\nA,line,4,0.1\n", "bad.csv:2: expected 6 fields, got 4"},
      {"series,style,x,y,y_low,y_high\n", "bad.csv: no rows"},
  };
  for (const auto& [text, message] : bad) {
    write_file(cwd_ / "bad.csv", text);
    const Result b = run("chart bad.csv --plot bad.png");
    EXPECT_EQ(b.code, 2) << describe(b);
    EXPECT_NE(b.err.find(message), std::string::npos) << b.err;
    EXPECT_FALSE(fs::exists(cwd_ / "bad.png"));
  }
  EXPECT_EQ(run("chart missing.csv --plot m.png").code, 2);
}
