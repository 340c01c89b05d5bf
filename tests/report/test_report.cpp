// dg-report's library: the run folder it reads is the one runner::Recording writes, and every way a
// folder can be missing or malformed is an InputError naming the file; the HTML cannot be broken
// out of by its data; the MCAP framing reads back record by record; the progress bar draws only
// where asked.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "map/mapper.hpp"
#include "report/html.hpp"
#include "report/mcap_writer.hpp"
#include "report/run_folder.hpp"
#include "report/view.hpp"
#include "runner/recording.hpp"
#include "util/progress.hpp"

namespace dg::report {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(DG_TEST_TMP) / name;  // in the build tree, each test its own
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

const Eigen::AlignedBox3d kBounds(Eigen::Vector3d(-5, -4, 0), Eigen::Vector3d(5, 4, 3));

// A swarm map that has seen the cylinder's -x face from the start.
map::OccupancyMap small_map() {
  map::Mapper mapper(map::MapperParams{kBounds, 0.2});
  map::Points cloud;
  for (float z = 0.5f; z < 2.5f; z += 0.1f) cloud.emplace_back(0.71f, 2.0f, z);
  mapper.insert(Eigen::Vector3d(-4, 0, 1.5), cloud);
  return map::OccupancyMap::decode(mapper.serialize(), kBounds, 0.2);
}

// A finished run folder of two drones, one joining at t = 1 s, written by the recorder itself.
fs::path write_run(const std::string& name) {
  const fs::path dir = fresh_dir(name);
  runner::Recording rec(dir.string());
  sim::World world(kBounds);
  world.add(sim::Cylinder{{1, 2}, 0.3, 0, 3});
  world.add(sim::Box{{2, -1, 0}, {3, 1, 2}});
  rec.world(world, Eigen::Vector3d(4, 0, 1.5), 0.2);
  rec.event(0.0, {1, formation::SwarmEvent::Kind::Join, {0}, {Eigen::Vector3d(-4, 0, 1.5)}});
  rec.event(1.0, {2, formation::SwarmEvent::Kind::Join, {1}, {Eigen::Vector3d(-4, 1, 1.5)}});
  formation::Assignment a;
  a.seq = 1;
  a.r = 0.8;
  rec.assignment(0.0, a);
  const map::OccupancyMap m = small_map();
  rec.map(0.5, m);
  rec.map(1.0, m);
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.05 * k;
    rec.state(t, 0, Eigen::Vector3d(-4 + t, 0, 1.5), Eigen::Vector3d(1, 0, 0));
    if (t >= 1.0) rec.state(t, 1, Eigen::Vector3d(-4 + t, 1, 1.5), Eigen::Vector3d(1, 0, 0));
    rec.dvs(t, formation::Dvs{Eigen::Vector3d(-4 + t, 0.5, 1.5), 0.8, 1.0});
    rec.safety(t, 0.01, t >= 1.0 ? 1.0 : INFINITY, 2.0 - t);
  }
  rec.summary(metrics::Summary{});
  return dir;
}

std::string error_of(const std::string& dir) {
  try {
    read_run(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(RunFolder, ReadsWhatTheRecordingWrites) {
  const auto run = read_run(write_run("ok").string());
  EXPECT_EQ(run.world.cylinders.size(), 1u);
  EXPECT_EQ(run.world.boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(run.world.agent_radius, 0.2);
  EXPECT_DOUBLE_EQ(run.world.goal[0], 4.0);
  ASSERT_EQ(run.agents.size(), 2u);
  EXPECT_EQ(run.agents.at(0).t.size(), 41u);
  EXPECT_EQ(run.agents.at(1).t.size(), 21u);
  EXPECT_DOUBLE_EQ(run.agents.at(1).p.back()[1], 1.0);
  EXPECT_EQ(run.dvs.t.size(), 41u);
  EXPECT_DOUBLE_EQ(run.dvs.column("r")[3], 0.8);
  EXPECT_TRUE(std::isnan(run.safety.column("min_agent_distance")[0])) << "non-finite is an empty field";
  ASSERT_EQ(run.events.size(), 2u);
  EXPECT_EQ(run.events[1].kind, "join");
  EXPECT_EQ(run.events[1].agents, std::vector<int>{1});
  ASSERT_EQ(run.assignments.size(), 1u);
  EXPECT_DOUBLE_EQ(run.assignments[0].r, 0.8);
  ASSERT_EQ(run.maps.size(), 2u);
  EXPECT_DOUBLE_EQ(run.maps[1].t, 1.0);
  EXPECT_DOUBLE_EQ(run.maps[1].resolution, 0.2);
  const auto centres = small_map().occupied_centres();
  ASSERT_GT(centres.size(), 5u);
  ASSERT_EQ(run.maps[1].points.size(), centres.size());
  for (std::size_t i = 0; i < centres.size(); ++i)
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(run.maps[1].points[i][a], centres[i](a), 5e-4) << "to the mm";
}

TEST(RunFolder, MissingMapIsAnOlderFolder) {
  const auto dir = write_run("no-map");
  fs::remove(dir / "map.jsonl");
  EXPECT_EQ(error_of(dir.string()), "");
  EXPECT_TRUE(read_run(dir.string()).maps.empty());
}

TEST(RunFolder, BadMapLineNamesTheLine) {
  const auto dir = write_run("bad-map");
  std::ofstream(dir / "map.jsonl", std::ios::app) << R"({"t": 2, "resolution": 0.2, "points": [[1, 2, 1], [1, 2]]})"
                                                  << "\n";
  EXPECT_NE(error_of(dir.string()).find("map.jsonl:3: each of 'points' must be [x, y, z]"), std::string::npos)
      << error_of(dir.string());
  write(dir / "map.jsonl", R"({"t": 0, "resolution": 0, "points": []})");
  EXPECT_NE(error_of(dir.string()).find("map.jsonl:1: key 'resolution' must be > 0"), std::string::npos)
      << error_of(dir.string());
  write(dir / "map.jsonl", "{\"t\": 0, \"resolution\": 0.2, \"points\": [[1, 2, 1]\n");
  EXPECT_NE(error_of(dir.string()).find("map.jsonl:1: not valid JSON"), std::string::npos) << error_of(dir.string());
}

TEST(RunFolder, ViewThinsTracksToTenHertzAndKeepsTheWorstSafety) {
  const auto view = run_view(read_run(write_run("view").string()), "view");
  EXPECT_EQ(view["kind"], "run");
  EXPECT_EQ(view["agents"][0]["t"].size(), 21u) << "41 samples at 20 Hz over 2 s";
  EXPECT_DOUBLE_EQ(view["thresholds"]["agent_distance"].get<double>(), 0.4);
  EXPECT_EQ(view["safety"]["min_agent_distance"][0].dump(), "null") << "what the page reads for 'nothing to measure'";
  EXPECT_EQ(view["safety"]["t"].size(), 41u) << "few samples are kept whole";
}

TEST(RunFolder, ViewShowsTheLastMapFromAbove) {
  const auto dir = write_run("view-map");
  const auto view = run_view(read_run(dir.string()), "view-map");
  ASSERT_FALSE(view["map"]["cells"].empty());
  for (const auto& c : view["map"]["cells"]) {
    EXPECT_NEAR(c[0].get<double>(), 0.7, 0.2) << "the cylinder's face seen from -x";
    EXPECT_NEAR(c[1].get<double>(), 2.0, 0.2);
  }
  fs::remove(dir / "map.jsonl");
  EXPECT_TRUE(run_view(read_run(dir.string()), "view-map")["map"].is_null());
}

TEST(RunFolder, MissingMetricsIsAnUnfinishedRun) {
  const auto dir = write_run("no-metrics");
  fs::remove(dir / "metrics.json");
  const std::string e = error_of(dir.string());
  EXPECT_NE(e.find("metrics.json: missing"), std::string::npos) << e;
  EXPECT_NE(e.find("did not finish"), std::string::npos) << e;
}

TEST(RunFolder, MissingStatesNamesTheFile) {
  const auto dir = write_run("no-states");
  fs::remove(dir / "states.csv");
  EXPECT_NE(error_of(dir.string()).find("states.csv: missing"), std::string::npos) << error_of(dir.string());
}

TEST(RunFolder, MissingWorldSaysWhy) {
  const auto dir = write_run("no-world");
  fs::remove(dir / "world.json");
  EXPECT_NE(error_of(dir.string()).find("world.json: missing"), std::string::npos) << error_of(dir.string());
}

TEST(RunFolder, CorruptJsonNamesTheFile) {
  const auto dir = write_run("corrupt");
  write(dir / "metrics.json", "{\"success\": tru");
  const std::string e = error_of(dir.string());
  EXPECT_NE(e.find("metrics.json: not valid JSON"), std::string::npos) << e;
}

TEST(RunFolder, WrongTypeNamesTheKey) {
  const auto dir = write_run("wrong-type");
  write(dir / "world.json", R"({"bounds": {"min": [0, 0, 0], "max": [1, 1, 1]}, "boxes": [], "cylinders": [],
                                "goal": [0, 0], "agent_radius": 0.2})");
  EXPECT_NE(error_of(dir.string()).find("world.json: key 'goal' must be [x, y, z]"), std::string::npos)
      << error_of(dir.string());
}

TEST(RunFolder, AFilterCountThatIsNoNumberNamesTheKey) {
  const auto dir = write_run("bad-filter");
  auto metrics = nlohmann::json::parse(std::ifstream(dir / "metrics.json"));
  metrics["safety_filter"] = {{"calls", 10}, {"activations", "many"}, {"max_correction", 1.0}};
  write(dir / "metrics.json", metrics.dump());
  EXPECT_NE(error_of(dir.string()).find("metrics.json, safety_filter: key 'activations'"), std::string::npos)
      << error_of(dir.string());
}

TEST(RunFolder, BadCsvLineNamesTheLine) {
  const auto dir = write_run("bad-line");
  std::ofstream(dir / "states.csv", std::ios::app) << "2.05,0,1.0,abc,1.5,0,0,0\n2.1,0,1\n";
  EXPECT_NE(error_of(dir.string()).find("states.csv:64: column 'y': 'abc' is not a number"), std::string::npos)
      << error_of(dir.string());
  write(dir / "states.csv", "t,agent,x,y\n");
  EXPECT_NE(error_of(dir.string()).find("states.csv:1: header is 't,agent,x,y'"), std::string::npos)
      << error_of(dir.string());
}

TEST(RunFolder, BadEventLineNamesTheLine) {
  const auto dir = write_run("bad-event");
  std::ofstream(dir / "events.jsonl", std::ios::app)
      << R"({"t": 3, "id": 3, "kind": "hover", "agents": [], "positions": []})"
      << "\n";
  EXPECT_NE(error_of(dir.string()).find("events.jsonl:3: key 'kind' must be"), std::string::npos)
      << error_of(dir.string());
}

TEST(RunFolder, NotAFolder) {
  EXPECT_NE(error_of("/nonexistent/run").find("/nonexistent/run: not a run folder"), std::string::npos);
}

TEST(Bench, TellsTheBenchmarksApartByTheirKeys) {
  for (const auto* name : {"bench-gap.json", "bench-paas.json", "bench-scale.json", "latency.json"}) {
    const auto view = bench_view(std::string(DG_TEST_DATA) + "/" + name);
    EXPECT_EQ(view["kind"], "bench");
    EXPECT_FALSE(view["rows"].empty());
  }
  EXPECT_EQ(bench_view(std::string(DG_TEST_DATA) + "/latency.json")["bench"], "latency");
  EXPECT_EQ(bench_view(std::string(DG_TEST_DATA) + "/bench-scale.json")["bench"], "scale");
  const auto dir = fresh_dir("bench");
  write(dir / "other.json", R"([{"name": "x"}])");
  EXPECT_THROW(bench_view((dir / "other.json").string()), InputError);
  write(dir / "gap.json", R"([{"method": "dg", "formation": "diamond4", "width": "wide", "trials": 1, "success_rate": 1,
                               "t_f_mean": null, "t_f_std": null, "min_clearance": 1, "min_agent_distance": 1}])");
  try {
    bench_view((dir / "gap.json").string());
    FAIL() << "a string width";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("record 1: key 'width' must be a number"), std::string::npos) << e.what();
  }
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Html, DataCannotEndItsScriptAndTheTitleIsEscaped) {
  const std::string page =
      html_page({{"title", "<b>run</b>"}, {"note", "</script><script>alert(1)</script>"}}, "go();");
  EXPECT_EQ(count(page, "</script>"), 2u) << "the data's and the bundle's own";
  EXPECT_NE(page.find("<title>&lt;b&gt;run&lt;/b&gt;</title>"), std::string::npos);
  EXPECT_NE(page.find("default-src 'none'"), std::string::npos) << "nothing may be fetched";
  EXPECT_THROW(html_page({}, "x = '</SCRIPT>';"), std::runtime_error);
}

// The records of an MCAP byte string, top level: opcode and content.
std::vector<std::pair<int, std::string>> records(const std::string& bytes, std::size_t from, std::size_t to) {
  std::vector<std::pair<int, std::string>> out;
  while (from < to) {
    std::uint64_t n = 0;
    for (int i = 0; i < 8; ++i) n |= std::uint64_t(static_cast<unsigned char>(bytes[from + 1 + i])) << (8 * i);
    out.emplace_back(static_cast<unsigned char>(bytes[from]), bytes.substr(from + 9, n));
    from += 9 + n;
  }
  EXPECT_EQ(from, to) << "records end exactly where the section ends";
  return out;
}

std::uint64_t le(const std::string& s, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t(static_cast<unsigned char>(s[at + i])) << (8 * i);
  return v;
}

TEST(Mcap, Crc32IsZlibs) { EXPECT_EQ(crc32("123456789"), 0xCBF43926u); }

TEST(Mcap, RecordsFrameAndReadBack) {
  std::ostringstream out;
  {
    McapWriter w(out, "test", 64);  // a chunk every message or two
    const auto schema = w.add_schema("s", "jsonschema", "{}");
    const auto channel = w.add_channel(schema, "/a", "json");
    for (int i = 0; i < 5; ++i) w.write(channel, 1000 * (5 - i), "{\"i\":" + std::to_string(i) + "}");
    w.close();
  }
  const std::string f = out.str();
  const std::string magic(kMcapMagic, 8);
  ASSERT_EQ(f.substr(0, 8), magic);
  ASSERT_EQ(f.substr(f.size() - 8), magic);
  const auto all = records(f, 8, f.size() - 8);
  ASSERT_GE(all.size(), 4u);
  EXPECT_EQ(all.front().first, int(McapOp::Header));
  ASSERT_EQ(all.back().first, int(McapOp::Footer));
  const std::string& footer = all.back().second;
  ASSERT_EQ(footer.size(), 20u);
  const std::uint64_t summary_start = le(footer, 0, 8);
  EXPECT_EQ(f[summary_start], char(McapOp::Schema)) << "the summary starts with its schema group";
  EXPECT_EQ(le(footer, 16, 4), crc32(f.substr(summary_start, f.size() - 8 - 4 - summary_start)));

  std::vector<std::string> messages;
  int chunks = 0;
  for (const auto& [op, content] : all) {
    if (op != int(McapOp::Chunk)) continue;
    ++chunks;
    const std::uint64_t size = le(content, 16, 8);
    const std::string body = content.substr(content.size() - size);
    EXPECT_EQ(le(content, 24, 4), crc32(body));
    for (const auto& [inner, m] : records(body, 0, body.size()))
      if (inner == int(McapOp::Message)) messages.push_back(m.substr(22));
  }
  EXPECT_GE(chunks, 2);
  ASSERT_EQ(messages.size(), 5u);
  EXPECT_EQ(messages[4], "{\"i\":4}");
  EXPECT_EQ(all[all.size() - 2].first, int(McapOp::SummaryOffset));
}

TEST(Progress, FormatsAndFitsTheTerminal) {
  const std::string line = util::format_progress("gap", 0.5, "28/56 missions", 12, 200);
  EXPECT_EQ(line, "gap [============>           ]  50%  28/56 missions  eta 12 s");
  EXPECT_EQ(util::format_progress("gap", 2.0, "", -1, 200), "gap [========================] 100%");
  EXPECT_EQ(util::format_progress("a-long-label", 0.1, "detail", 5, 20).size(), 19u);
}

std::string drawn(bool draw) {
  char* buf = nullptr;
  std::size_t size = 0;
  std::FILE* out = open_memstream(&buf, &size);
  {
    util::ProgressBar bar("run", out, draw);
    bar.update(1, 4);
    bar.update(4, 4);
  }
  std::fclose(out);
  std::string text(buf, size);
  std::free(buf);
  return text;
}

TEST(Progress, DrawsOnlyWhereAskedAndEndsItsLine) {
  EXPECT_EQ(drawn(false), "") << "no terminal, no bar";
  const std::string text = drawn(true);
  EXPECT_NE(text.find("\rrun ["), std::string::npos);
  EXPECT_NE(text.find("100%"), std::string::npos) << "the last update always draws";
  EXPECT_EQ(text.back(), '\n');
}

int exit_code(const std::string& command) {
  const int status = std::system((command + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Cli, BadInputExitsWithTwo) {
  const std::string report = DG_REPORT;
  EXPECT_EQ(exit_code(report + " /nonexistent/run"), 2);
  const auto dir = write_run("cli");
  fs::remove(dir / "states.csv");
  EXPECT_EQ(exit_code(report + " " + dir.string()), 2);
  EXPECT_EQ(exit_code(report + " --bench " + (dir / "metrics.json").string()), 2) << "not a benchmark";
}

}  // namespace
}  // namespace dg::report
