#include "io/run_dir.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <utility>
#include <vector>

#include "common/error.h"

namespace fs = std::filesystem;

namespace frdp {

namespace {
fs::path Target(const std::string& final_path, const std::string& marker) {
  FRDP_THROW_UNLESS(!final_path.empty(), "output directory name is empty");
  fs::path p = fs::absolute(fs::path(final_path)).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  std::error_code ec;
  if (fs::exists(p, ec)) {
    FRDP_THROW_UNLESS(fs::is_directory(p) && fs::exists(p / marker),
                      Str("output '", final_path, "' exists and is not a frdp ",
                          marker == "result.json" ? "run" : "output", " directory (no ", marker,
                          " in it); refusing to overwrite it"));
  }
  return p;
}
// The pid of a temporary PREFIX + "PID" or PREFIX + "PID.old", else 0.
pid_t TemporaryPid(const std::string& entry, const std::string& prefix, bool* old) {
  if (!entry.starts_with(prefix)) return 0;
  std::string rest = entry.substr(prefix.size());
  *old = rest.ends_with(".old");
  if (*old) rest.resize(rest.size() - 4);
  if (rest.empty() || rest.find_first_not_of("0123456789") != std::string::npos) return 0;
  return static_cast<pid_t>(std::strtol(rest.c_str(), nullptr, 10));
}

bool ProcessAlive(pid_t pid) { return pid == getpid() || kill(pid, 0) == 0 || errno == EPERM; }

// What a killed run at `p` left: its temporary directories are removed, and an old run
// moved aside by a replace that was killed before the new run took its place is put back.
void RecoverLeftovers(const fs::path& p, const std::string& marker) {
  std::error_code ec;
  const std::string prefix = Str(".", p.filename().string(), ".tmp-");
  std::vector<fs::path> dead_tmp, dead_old;
  for (const auto& e : fs::directory_iterator(p.parent_path(), ec)) {
    bool old = false;
    const pid_t pid = TemporaryPid(e.path().filename().string(), prefix, &old);
    if (pid <= 0 || ProcessAlive(pid)) continue;
    (old ? dead_old : dead_tmp).push_back(e.path());
  }
  for (const fs::path& o : dead_old) {
    if (!fs::exists(p, ec) && fs::exists(o / marker, ec)) fs::rename(o, p, ec);
    if (fs::exists(o, ec)) fs::remove_all(o, ec);
  }
  for (const fs::path& t : dead_tmp) fs::remove_all(t, ec);
}

// The "FILE.tmp-PID" siblings of `path` that a killed WriteFileAtomic left.
void RemoveDeadFileTemporaries(const fs::path& path) {
  std::error_code ec;
  const std::string prefix = Str(path.filename().string(), ".tmp-");
  std::vector<fs::path> dead;
  for (const auto& e : fs::directory_iterator(path.parent_path(), ec)) {
    bool old = false;
    const pid_t pid = TemporaryPid(e.path().filename().string(), prefix, &old);
    if (pid > 0 && !old && !ProcessAlive(pid) && e.is_regular_file(ec)) dead.push_back(e.path());
  }
  for (const fs::path& t : dead) fs::remove(t, ec);
}
}  // namespace

bool IsInsideDirectory(const std::string& path, const std::string& dir) {
  std::error_code ec;
  const fs::path d = fs::weakly_canonical(fs::absolute(dir), ec);
  if (ec) return false;
  const fs::path f = fs::weakly_canonical(fs::absolute(path), ec);
  if (ec) return false;
  auto fi = f.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++fi) {
    if (di->empty() && std::next(di) == d.end()) break;  // a trailing separator
    if (fi == f.end() || *fi != *di) return false;
  }
  return true;
}

void RunDir::ValidateTarget(const std::string& final_path, const std::string& marker) {
  Target(final_path, marker);
}

RunDir::RunDir(const std::string& final_path, std::string marker)
    : final_(final_path), marker_(std::move(marker)) {
  const fs::path p = Target(final_path, marker_);
  std::error_code ec;
  fs::path parent = p.parent_path();
  fs::create_directories(parent, ec);
  FRDP_THROW_UNLESS(!ec, Str("cannot create directory '", parent.string(), "': ", ec.message()));
  final_ = p.string();
  RecoverLeftovers(p, marker_);
  tmp_ = (parent / Str(".", p.filename().string(), ".tmp-", getpid())).string();
  fs::remove_all(tmp_, ec);
  fs::create_directory(tmp_, ec);
  FRDP_THROW_UNLESS(!ec, Str("cannot create directory '", tmp_, "': ", ec.message()));
}

RunDir::~RunDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }
}

std::string RunDir::Path(const std::string& name) const { return (fs::path(tmp_) / name).string(); }

void RunDir::Commit() {
  std::error_code ec;
  const std::string old = tmp_ + ".old";
  if (fs::exists(final_)) {
    fs::rename(final_, old, ec);
    FRDP_THROW_UNLESS(!ec, Str("cannot move old run '", final_, "' aside: ", ec.message()));
  }
  fs::rename(tmp_, final_, ec);
  FRDP_THROW_UNLESS(!ec, Str("cannot rename '", tmp_, "' to '", final_, "': ", ec.message()));
  committed_ = true;
  fs::remove_all(old, ec);
}

void WriteFileAtomic(const std::string& path, const std::string& text) {
  RemoveDeadFileTemporaries(fs::absolute(fs::path(path)).lexically_normal());
  const std::string tmp = path + ".tmp-" + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    FRDP_THROW_UNLESS(out.good(), Str("cannot write '", path, "'"));
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw UserError(Str("error writing '", path, "'"));
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  FRDP_THROW_UNLESS(!ec, Str("cannot rename '", tmp, "' to '", path, "': ", ec.message()));
}

}  // namespace frdp
