#include "sim/sweep/sweep_results.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "sim/io/atomic_file.h"
#include "sim/io/errors.h"
#include "sim/io/json.h"

namespace armsim::sim {
namespace fs = std::filesystem;
namespace {

constexpr const char* kJournal = "journal.jsonl";
constexpr const char* kPlan = "sweep.json";

void Flatten(const Json& j, const std::string& prefix, Json& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    const Json& v = *it;
    if (v.is_object()) {
      Flatten(v, key, out);
    } else if (v.is_boolean()) {
      out[key] = v.get<bool>() ? 1 : 0;
    } else if (v.is_number() || v.is_null()) {  // null: a NaN as nlohmann writes it
      out[key] = v;
    }
  }
}

/// Appends ",text" (separately: GCC 12's -Wrestrict misfires on "," + std::string).
void Cell(std::string& row, const std::string& text) {
  row += ',';
  row += text;
}

/// CSV field: quoted when it holds a comma, quote or line break.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

std::string NumberText(const Json& v) {
  if (v.is_null()) return "nan";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  return FormatDouble(v.get<double>());
}

double NumberOf(const Json& v) {
  if (v.is_null() || !v.is_number()) return std::numeric_limits<double>::quiet_NaN();
  return v.get<double>();
}

/// Where one run's line lies: which journal, at which byte.
struct Loc {
  std::uint32_t file = std::numeric_limits<std::uint32_t>::max();
  std::uint64_t offset = 0;
  bool found() const { return file != std::numeric_limits<std::uint32_t>::max(); }
};

/// Calls fn(offset, line) for every complete line of a journal; a last line without its newline
/// (a kill while writing) is not a line. Returns the end of the last complete line.
template <class Fn>
std::uint64_t ForEachLine(const std::string& path, Fn&& fn) {
  std::ifstream in(path, std::ios::binary);
  std::uint64_t offset = 0, good_end = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline after it: cut short
    fn(offset, line);
    offset += line.size() + 1;
    good_end = offset;
  }
  return good_end;
}

// A journal line as SweepJournal::Append writes it: `run` (index) and `status` ("ok" or "failed")
// at least. Anything else is a corrupt journal, bad input (exit 2), never a run counted as failed.
Json ParseLine(const std::string& path, std::uint64_t offset, const std::string& line) {
  std::string what;
  Json j;
  try {
    j = Json::parse(line);
  } catch (const std::exception& e) {
    what = e.what();
  }
  if (what.empty()) {
    if (!j.is_object() || !j.contains("run") || !j["run"].is_number_unsigned())
      what = "no run index";
    else if (!j.contains("status") || !j["status"].is_string() ||
             (j["status"] != "ok" && j["status"] != "failed"))
      what = "no status ok or failed";
    else if (j["status"] == "ok" && (!j.contains("variants") || !j["variants"].is_array()))
      what = "an ok run without its variants' metrics";
  }
  if (!what.empty())
    throw InputError(path + ": corrupt journal line at byte " + std::to_string(offset) + " (" +
                     what + "); move the folder aside and rerun");
  return j;
}

Json PlanJson(const SweepSpec& spec, const Shard& shard) {
  Json axes = Json::array();
  for (const SweepAxis& a : spec.axes)
    axes.push_back({{"name", a.name},
                    {"keys", a.keys},
                    {"values", a.values},
                    {"labels", a.labels},
                    {"log", a.log}});
  Json variants = Json::array();
  for (const SweepVariant& v : spec.variants)
    variants.push_back({{"name", v.name}, {"tracker", v.tracker_yaml}});
  return Json{
      {"sweep", spec.name},
      {"file", spec.file},
      {"description", spec.description},
      {"base", spec.base},
      {"fingerprint", SweepFingerprint(spec)},
      {"shard", shard.Text()},
      {"runs", spec.RunCount()},
      {"runs_in_shard", shard.RunsOf(spec.RunCount())},
      {"points", spec.PointCount()},
      {"repeats", spec.repeats},
      {"seed", spec.seed},
      {"mode", spec.zip ? "zip" : "grid"},
      {"set", spec.set},
      {"axes", axes},
      {"variants", variants},
      {"plot", {{"metrics", spec.plot_metrics}, {"band", spec.band}, {"log_y", spec.plot_log_y}}}};
}

}  // namespace

std::size_t Shard::RunsOf(std::size_t total) const {
  const auto n = static_cast<std::size_t>(count), i = static_cast<std::size_t>(index - 1);
  return total / n + (i < total % n ? 1 : 0);
}

Json FlattenMetrics(const Json& metrics) {
  Json out = Json::object();
  Json m = metrics;
  m.erase("timing");  // wall-clock figures: not results
  m.erase("expect");
  m.erase("seed");  // results.csv has the run's seed in its own column
  // the tracker's settings and how the run was scored: configuration, named by the variant column
  m.erase("tracker");
  m.erase("scoring");
  Flatten(m, "", out);
  return out;
}

SweepJournal::SweepJournal(const std::string& dir) : path_((fs::path(dir) / kJournal).string()) {
  std::uint64_t good_end = 0;
  if (fs::exists(path_)) {
    good_end = ForEachLine(path_, [&](std::uint64_t offset, const std::string& line) {
      done_.insert(ParseLine(path_, offset, line)["run"].get<std::size_t>());
    });
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path_ + ": cannot open journal: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) == 0 && static_cast<std::uint64_t>(st.st_size) > good_end) {
    // the last line was cut short by a kill: drop it, its run is run again
    if (::ftruncate(fd_, static_cast<off_t>(good_end)) != 0)
      throw std::runtime_error(path_ +
                               ": cannot cut the unfinished last line: " + std::strerror(errno));
  }
}

SweepJournal::~SweepJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void SweepJournal::Append(const SweepRecord& r) {
  Json j{{"run", r.index}, {"status", r.status}};
  if (!r.message.empty()) j["message"] = r.message;
  Json variants = Json::array();
  for (const auto& [name, metrics] : r.variants)
    variants.push_back(Json{{"name", name}, {"metrics", metrics}});
  j["variants"] = variants;
  j["wall_s"] = r.wall_s;
  const std::string line = DumpJson(j, -1) + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  struct stat st {};
  const off_t before = ::fstat(fd_, &st) == 0 ? st.st_size : -1;
  const char* p = line.data();
  std::size_t left = line.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      if (before >= 0 && ::ftruncate(fd_, before) != 0) { /* the line stays cut: resume drops it */
      }
      throw std::runtime_error(path_ + ": cannot append: " + std::strerror(err));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fdatasync(fd_) != 0)
    throw std::runtime_error(path_ + ": fsync failed: " + std::strerror(errno));
  done_.insert(r.index);
}

void WriteOrCheckPlan(const SweepSpec& spec, const std::string& dir, const Shard& shard) {
  const std::string path = (fs::path(dir) / kPlan).string();
  if (fs::exists(path)) {
    const SweepPlan old = ReadPlan(dir);
    if (old.fingerprint != SweepFingerprint(spec))
      throw ScenarioError(dir + ": holds the results of another sweep (" + old.spec.name +
                          ", fingerprint " + old.fingerprint + " ≠ " + SweepFingerprint(spec) +
                          "); use another folder");
    if (old.shard.index != shard.index || old.shard.count != shard.count)
      throw ScenarioError(dir + ": holds shard " + old.shard.Text() + " of this sweep, not " +
                          shard.Text());
    return;
  }
  WriteFileAtomic(path, DumpJson(PlanJson(spec, shard)) + "\n");
}

SweepPlan ReadPlan(const std::string& dir) {
  const std::string path = (fs::path(dir) / kPlan).string();
  std::ifstream in(path);
  if (!in) throw ScenarioError(dir + ": not a sweep folder (no " + kPlan + ")");
  SweepPlan p;
  try {
    const Json j = Json::parse(in);
    SweepSpec& s = p.spec;
    s.name = j.at("sweep").get<std::string>();
    s.file = j.at("file").get<std::string>();
    s.description = j.at("description").get<std::string>();
    s.base = j.at("base").get<std::string>();
    s.repeats = j.at("repeats").get<int>();
    s.seed = j.at("seed").get<std::uint64_t>();
    s.zip = j.at("mode").get<std::string>() == "zip";
    s.set = j.at("set").get<std::vector<std::string>>();
    for (const Json& a : j.at("axes")) {
      SweepAxis ax;
      ax.name = a.at("name").get<std::string>();
      ax.keys = a.at("keys").get<std::vector<std::string>>();
      ax.values = a.at("values").get<std::vector<std::string>>();
      if (a.contains("labels")) ax.labels = a.at("labels").get<std::vector<std::string>>();
      if (!ax.labels.empty() && ax.labels.size() != ax.values.size())
        throw std::runtime_error("an axis with " + std::to_string(ax.labels.size()) +
                                 " labels for " + std::to_string(ax.values.size()) + " values");
      ax.log = a.at("log").get<bool>();
      s.axes.push_back(ax);
    }
    for (const Json& v : j.at("variants"))
      s.variants.push_back({v.at("name").get<std::string>(), v.at("tracker").get<std::string>()});
    s.plot_metrics = j.at("plot").at("metrics").get<std::vector<std::string>>();
    s.band = j.at("plot").at("band").get<std::string>();
    s.plot_log_y = j.at("plot").at("log_y").get<bool>();
    p.fingerprint = j.at("fingerprint").get<std::string>();
    const std::string shard = j.at("shard").get<std::string>();
    const auto slash = shard.find('/');
    p.shard.index = std::stoi(shard.substr(0, slash));
    p.shard.count = std::stoi(shard.substr(slash + 1));
    if (s.axes.empty() || s.repeats < 1 || p.shard.count < 1 || p.shard.index < 1 ||
        p.shard.index > p.shard.count)
      throw std::runtime_error("inconsistent plan");
    for (const SweepAxis& a : s.axes)
      if (a.values.empty()) throw std::runtime_error("an axis without values");
  } catch (const std::exception& e) {
    throw ScenarioError(path + ": unreadable sweep plan: " + e.what());
  }
  return p;
}

RepeatStats StatsOf(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  RepeatStats s;
  s.n = v.size();
  if (v.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.mean = s.std = s.median = s.p95 = s.p25 = s.p75 = s.min = s.max = nan;
    return s;
  }
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  auto pct = [&](double p) {  // type 7: h = (n − 1)·p, linear between its neighbours
    const double h = (static_cast<double>(v.size()) - 1.0) * p;
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  s.median = pct(0.5), s.p95 = pct(0.95), s.p25 = pct(0.25), s.p75 = pct(0.75);
  s.min = v.front(), s.max = v.back();
  return s;
}

SweepTally WriteSweepTables(const SweepSpec& spec, const std::vector<std::string>& dirs,
                            const Shard& expected, const std::string& out_dir, bool write_journal) {
  const std::size_t total = spec.RunCount();
  const std::vector<std::string> names = spec.VariantNames();
  // pass 1: where each run's line is (the first journal holding it wins), and the metric columns
  std::vector<Loc> loc(total);
  std::vector<std::string> journals;
  std::map<std::string, int> seen_columns;  // name → 1 (the union over all runs)
  std::size_t first_ok = total;
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    const std::string path = (fs::path(dirs[d]) / kJournal).string();
    journals.push_back(path);
    if (!fs::exists(path)) continue;
    ForEachLine(path, [&](std::uint64_t offset, const std::string& line) {
      const Json j = ParseLine(path, offset, line);
      const auto k = j["run"].get<std::size_t>();
      if (k >= total)
        throw std::runtime_error(path + ": run " + std::to_string(k) + " is not in this sweep");
      if (loc[k].found()) return;
      loc[k] = Loc{static_cast<std::uint32_t>(d), offset};
      if (j.value("status", "") == "ok") {
        first_ok = std::min(first_ok, k);
        for (const Json& v : j["variants"])
          for (auto it = v["metrics"].begin(); it != v["metrics"].end(); ++it)
            seen_columns[it.key()] = 1;
      }
    });
  }
  std::vector<std::ifstream> in;
  for (const std::string& p : journals) in.emplace_back(p, std::ios::binary);
  std::string line;  // the last line read
  auto read = [&](std::size_t k) {
    std::ifstream& f = in[loc[k].file];
    f.clear();
    f.seekg(static_cast<std::streamoff>(loc[k].offset));
    std::getline(f, line);
    return ParseLine(journals[loc[k].file], loc[k].offset, line);
  };
  // columns: in the order of the lowest-numbered successful run, the rest (a metric only some
  // runs have) sorted after them — the same whatever order the runs finished in
  std::vector<std::string> columns;
  if (first_ok < total) {
    const Json j = read(first_ok);
    for (const Json& v : j["variants"])
      for (auto it = v["metrics"].begin(); it != v["metrics"].end(); ++it)
        if (seen_columns[it.key()] == 1) columns.push_back(it.key()), seen_columns[it.key()] = 2;
  }
  for (const auto& [name, state] : seen_columns)
    if (state == 1) columns.push_back(name);
  std::map<std::string, std::size_t> column_index;
  for (std::size_t c = 0; c < columns.size(); ++c) column_index[columns[c]] = c;

  fs::create_directories(out_dir);
  AtomicFileWriter results((fs::path(out_dir) / "results.csv").string());
  AtomicFileWriter summary((fs::path(out_dir) / "summary.csv").string());
  std::unique_ptr<AtomicFileWriter> journal;
  if (write_journal)
    journal = std::make_unique<AtomicFileWriter>((fs::path(out_dir) / kJournal).string());
  std::string head = "run,point,repeat,seed";
  std::string shead = "point";
  for (const SweepAxis& a : spec.axes) Cell(head, CsvField(a.name)), Cell(shead, CsvField(a.name));
  head += ",variant,status,message";
  shead += ",variant,n_ok,n_failed";
  for (const std::string& c : columns) {
    Cell(head, CsvField(c));
    for (const char* st : {"mean", "std", "median", "p95"}) Cell(shead, CsvField(c + "." + st));
  }
  results.Write(head + "\n");
  summary.Write(shead + "\n");

  SweepTally tally;
  tally.expected = expected.RunsOf(total);
  std::vector<std::size_t> plot_column;
  for (const std::string& m : spec.plot_metrics) {
    const auto it = column_index.find(m);
    plot_column.push_back(it == column_index.end() ? columns.size() : it->second);
  }
  // pass 2, point by point in run order: rows, then the point's summary
  const auto repeats = static_cast<std::size_t>(spec.repeats);
  std::string row;
  for (std::size_t p = 0; p < spec.PointCount(); ++p) {
    // values[variant][column][repeat], only this point's
    std::vector<std::vector<std::vector<double>>> values(
        names.size(), std::vector<std::vector<double>>(columns.size()));
    std::size_t n_ok = 0, n_failed = 0, n_present = 0;
    const SweepRun point_run = ExpandRun(spec, p * repeats);
    for (std::size_t r = 0; r < repeats; ++r) {
      const std::size_t k = p * repeats + r;
      if (!expected.Holds(k)) continue;
      if (!loc[k].found()) {
        if (tally.missing.size() < 20) tally.missing.push_back(k);
        ++tally.missing_count;
        continue;
      }
      ++n_present;
      const Json j = read(k);
      if (journal) journal->Write(line + "\n");
      const bool ok = j.value("status", "") == "ok";
      ok ? ++n_ok : ++n_failed;
      const SweepRun run = ExpandRun(spec, k);
      for (std::size_t v = 0; v < names.size(); ++v) {
        row = std::to_string(k);
        for (std::size_t x : {p, r, static_cast<std::size_t>(run.seed)})
          Cell(row, std::to_string(x));
        for (const std::string& val : run.values) Cell(row, CsvField(val));
        Cell(row, CsvField(names[v]));
        Cell(row, ok ? "ok" : "failed");
        Cell(row, CsvField(j.value("message", "")));
        const Json* metrics = nullptr;
        if (ok)
          for (const Json& vj : j["variants"])
            if (vj.value("name", "") == names[v]) metrics = &vj["metrics"];
        for (std::size_t c = 0; c < columns.size(); ++c) {
          row += ",";
          if (metrics == nullptr || !metrics->contains(columns[c])) continue;
          const Json& x = (*metrics)[columns[c]];
          row += NumberText(x);
          values[v][c].push_back(NumberOf(x));
        }
        results.Write(row + "\n");
      }
    }
    if (n_present == 0) continue;  // a shard's folder: points it holds no run of
    tally.ok += n_ok, tally.failed += n_failed;
    for (std::size_t v = 0; v < names.size(); ++v) {
      row = std::to_string(p);
      for (const std::string& val : point_run.values) Cell(row, CsvField(val));
      Cell(row, CsvField(names[v]));
      Cell(row, std::to_string(n_ok));
      Cell(row, std::to_string(n_failed));
      for (std::size_t c = 0; c < columns.size(); ++c) {
        const RepeatStats s = StatsOf(values[v][c]);
        for (double x : {s.mean, s.std, s.median, s.p95}) Cell(row, FormatDouble(x));
      }
      summary.Write(row + "\n");
      PointStats ps{p, v, {}};
      for (std::size_t c : plot_column)
        ps.metrics.push_back(c < columns.size() ? StatsOf(values[v][c]) : StatsOf({}));
      tally.plot.push_back(std::move(ps));
    }
  }
  results.Commit();
  summary.Commit();
  if (journal) journal->Commit();
  return tally;
}

}  // namespace armsim::sim
