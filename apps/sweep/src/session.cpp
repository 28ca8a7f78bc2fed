#include "session.h"

#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <unordered_map>

#include <fmt/core.h>

#include "mixlab/sweep/errors.h"
#include "mixlab/sweep/key.h"

namespace mixlab::sweep::detail {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kSchemaVersion = "1";

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS sweep(name TEXT PRIMARY KEY, value TEXT);
CREATE TABLE IF NOT EXISTS jobs(job_index INTEGER PRIMARY KEY, key TEXT NOT NULL UNIQUE,
                                config TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS runs(key TEXT PRIMARY KEY, config TEXT NOT NULL, summary TEXT NOT NULL,
                                files TEXT NOT NULL, started_utc TEXT, finished_utc TEXT,
                                wall_s REAL, worker TEXT);
CREATE TABLE IF NOT EXISTS failures(id INTEGER PRIMARY KEY, key TEXT NOT NULL,
                                    config TEXT NOT NULL, message TEXT NOT NULL,
                                    started_utc TEXT, failed_utc TEXT, wall_s REAL, worker TEXT);
)sql";

std::vector<std::string> files_in(const fs::path& folder, const fs::path& relative_to) {
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder))
    if (entry.is_regular_file())
      files.push_back(entry.path().lexically_relative(relative_to).generic_string());
  std::sort(files.begin(), files.end());
  return files;
}

std::string metadata(Connection& db, const std::string& name) {
  auto s = db.prepare("SELECT value FROM sweep WHERE name = ?1");
  s.bind(1, name);
  return s.step() ? s.text(0) : std::string();
}

}  // namespace

json to_json(const Outcome& o) {
  return json{{"index", o.index},
              {"ok", o.ok},
              {"summary", o.summary},
              {"files", o.files},
              {"error", o.error},
              {"started_utc", o.started_utc},
              {"finished_utc", o.finished_utc},
              {"wall_s", o.wall_s},
              {"worker", o.worker}};
}

Outcome outcome_from_json(const json& j) {
  Outcome o;
  o.index = j.at("index").get<std::size_t>();
  o.ok = j.at("ok").get<bool>();
  o.summary = j.at("summary").get<std::string>();
  o.files = j.at("files").get<std::vector<std::string>>();
  o.error = j.at("error").get<std::string>();
  o.started_utc = j.at("started_utc").get<std::string>();
  o.finished_utc = j.at("finished_utc").get<std::string>();
  o.wall_s = j.at("wall_s").get<double>();
  o.worker = j.at("worker").get<std::string>();
  return o;
}

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()) % 1000;
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return fmt::format("{}.{:03d}Z", buf, static_cast<int>(ms.count()));
}

Outcome execute_one(const Sweep& sweep, const RunFunction& run, std::size_t index,
                    const Layout& layout, const std::string& worker) {
  Outcome o;
  o.index = index;
  o.worker = worker;
  o.started_utc = utc_now();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    RunContext context;
    context.key = sweep.key(index);
    context.job_index = index;
    context.run_dir = layout.run_root / context.key;
    // Files of an earlier attempt that never committed (killed, failed) must not be listed as
    // this run's output.
    fs::remove_all(context.run_dir);
    fs::create_directories(context.run_dir);
    const json summary = run(sweep.config(index), context);
    try {
      o.summary = canonical_text(summary);
    } catch (const SweepInputError&) {
      throw std::runtime_error(fmt::format(
          "the run's summary holds a NaN or infinite number, which JSON text cannot carry: {}",
          summary.dump()));
    }
    o.files = files_in(context.run_dir, layout.db_folder);
    o.ok = true;
  } catch (const std::exception& e) {
    o.error = e.what();
  } catch (...) {
    o.error = "the run threw something that is not a std::exception";
  }
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.finished_utc = utc_now();
  return o;
}

Session::Session(const Sweep& sweep, const RunnerOptions& options)
    : sweep_(sweep), observer_(options.progress), start_(std::chrono::steady_clock::now()) {
  if (options.database.empty())
    throw SweepInputError(
        "run_sweep: options.database is empty, but a results database path is required");
  const fs::path db_path = fs::absolute(options.database);
  layout_.db_folder = db_path.parent_path();
  layout_.run_root = options.run_root.empty()
                         ? layout_.db_folder / (db_path.stem().string() + "-runs")
                         : fs::absolute(options.run_root);
  layout_.run_root = layout_.run_root.lexically_normal();

  db_ = std::make_unique<Connection>(db_path, Connection::Mode::read_write_create);
  Connection& db = *db_;
  // WAL: readers (sqlite3, pandas) never block the writer; synchronous=FULL makes every committed
  // run durable even across a power cut, which costs little next to a run's duration.
  db.exec("PRAGMA journal_mode=WAL");
  db.exec("PRAGMA synchronous=FULL");

  const bool had_runs_table = db.has_table("runs");
  const bool had_sweep_table = db.has_table("sweep");
  if (had_runs_table && !had_sweep_table)
    throw SweepInputError(fmt::format(
        "run_sweep: {} has a `runs` table but no `sweep` table, so it was not written by the "
        "mixlab sweep runner; choose another database file",
        db_path.string()));
  {
    Transaction t(db);
    db.exec(kSchema);
    const std::string stored_id = metadata(db, "sweep_id");
    if (stored_id.empty()) {
      auto put = db.prepare("INSERT INTO sweep(name, value) VALUES (?1, ?2)");
      const std::pair<std::string, std::string> rows[] = {
          {"schema_version", kSchemaVersion}, {"sweep_name", sweep.name()},
          {"sweep_id", sweep.id()},           {"job_count", std::to_string(sweep.size())},
          {"created_utc", utc_now()},         {"description", sweep.description().dump()}};
      for (const auto& [name, value] : rows) {
        put.reset();
        put.bind(1, name).bind(2, value).run();
      }
      auto job = db.prepare("INSERT INTO jobs(job_index, key, config) VALUES (?1, ?2, ?3)");
      for (std::size_t i = 0; i < sweep.size(); ++i) {
        job.reset();
        job.bind(1, static_cast<std::int64_t>(i))
            .bind(2, sweep.key(i))
            .bind(3, sweep.config_text(i))
            .run();
      }
    } else if (stored_id != sweep.id()) {
      throw SweepInputError(fmt::format(
          "run_sweep: {} belongs to another sweep ('{}', {} jobs, id {}) than this one ('{}', {} "
          "jobs, id {}); a results database holds exactly one sweep, so use a new file for "
          "this one",
          db_path.string(), metadata(db, "sweep_name"), metadata(db, "job_count"),
          stored_id.substr(0, 12), sweep.name(), sweep.size(), sweep.id().substr(0, 12)));
    }
    t.commit();
  }

  // Earlier rows, checked against the jobs' config text so that a key can never stand for
  // another config.
  std::unordered_map<std::string, std::size_t> index_of;
  for (std::size_t i = 0; i < sweep.size(); ++i) index_of.emplace(sweep.key(i), i);
  result_.runs.resize(sweep.size());
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    result_.runs[i].index = i;
    result_.runs[i].key = sweep.key(i);
  }
  std::size_t stored_rows = 0;
  auto rows = db.prepare("SELECT key, config, summary, files FROM runs");
  while (rows.step()) {
    ++stored_rows;
    const std::string key = rows.text(0);
    const auto it = index_of.find(key);
    if (it == index_of.end()) continue;  // cannot happen with a matching sweep id
    const std::size_t i = it->second;
    if (rows.text(1) != sweep.config_text(i))
      throw KeyCollisionError(fmt::format(
          "run_sweep: {}: the stored run with key {} has config {} but job {} with that key has "
          "config {}; refusing to use the row (hash collision or edited database)",
          db_path.string(), key, rows.text(1), i, sweep.config_text(i)));
    RunRecord& r = result_.runs[i];
    r.status = RunStatus::earlier;
    r.summary = json::parse(rows.text(2));
    r.files = json::parse(rows.text(3)).get<std::vector<std::string>>();
    ++earlier_;
  }
  if (!options.resume && stored_rows > 0)
    throw SweepInputError(fmt::format(
        "run_sweep: {} already holds {} finished runs of this sweep; resume it (--resume) or "
        "choose a new database file",
        db_path.string(), stored_rows));
  for (std::size_t i = 0; i < sweep.size(); ++i)
    if (result_.runs[i].status != RunStatus::earlier) pending_.push_back(i);
  if (observer_) observer_->on_start(progress());
}

Progress Session::progress() const {
  Progress p;
  p.total = sweep_.size();
  p.already_done = earlier_;
  p.finished = finished_;
  p.failed = failed_;
  p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return p;
}

void Session::commit(const Outcome& o) {
  Connection& db = *db_;
  const std::size_t i = o.index;
  if (i >= sweep_.size() || result_.runs[i].status == RunStatus::earlier ||
      result_.runs[i].status == RunStatus::finished)
    throw DatabaseError(
        fmt::format("run_sweep: outcome for job {} is not expected (already "
                    "recorded or out of range)",
                    i));
  Transaction t(db);
  if (o.ok) {
    auto s = db.prepare(
        "INSERT INTO runs(key, config, summary, files, started_utc, finished_utc, wall_s, worker) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    s.bind(1, sweep_.key(i)).bind(2, sweep_.config_text(i)).bind(3, o.summary);
    s.bind(4, json(o.files).dump()).bind(5, o.started_utc).bind(6, o.finished_utc);
    s.bind(7, o.wall_s).bind(8, o.worker).run();
  } else {
    auto s = db.prepare(
        "INSERT INTO failures(key, config, message, started_utc, failed_utc, wall_s, worker) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
    s.bind(1, sweep_.key(i)).bind(2, sweep_.config_text(i)).bind(3, o.error);
    s.bind(4, o.started_utc).bind(5, o.finished_utc).bind(6, o.wall_s).bind(7, o.worker).run();
  }
  t.commit();

  RunRecord& r = result_.runs[i];
  if (o.ok) {
    r.status = RunStatus::finished;
    r.summary = json::parse(o.summary);
    r.files = o.files;
    ++finished_;
  } else {
    r.status = RunStatus::failed;
    r.error = o.error;
    ++failed_;
  }
  if (observer_) observer_->on_run(progress(), r.key, o.ok);
}

SweepResult Session::finish(bool stopped) {
  result_.earlier = earlier_;
  result_.finished = finished_;
  result_.failed = failed_;
  result_.not_run = sweep_.size() - earlier_ - finished_ - failed_;
  result_.stopped = stopped && result_.not_run > 0;
  if (observer_) observer_->on_finish(progress(), result_.stopped);
  return std::move(result_);
}

}  // namespace mixlab::sweep::detail

namespace mixlab::sweep {

std::string process_name() {
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  return fmt::format("{}/pid{}", host, ::getpid());
}

}  // namespace mixlab::sweep
