#include "io/run_dir.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"

namespace fs = std::filesystem;

namespace frdp {

namespace {
fs::path Target(const std::string& final_path) {
  FRDP_THROW_UNLESS(!final_path.empty(), "output directory name is empty");
  fs::path p = fs::absolute(fs::path(final_path)).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  std::error_code ec;
  if (fs::exists(p, ec)) {
    FRDP_THROW_UNLESS(fs::is_directory(p) && fs::exists(p / "result.json"),
                      Str("output '", final_path,
                          "' exists and is not a frdp run directory; refusing to overwrite it"));
  }
  return p;
}
}  // namespace

void RunDir::ValidateTarget(const std::string& final_path) { Target(final_path); }

RunDir::RunDir(const std::string& final_path) : final_(final_path) {
  const fs::path p = Target(final_path);
  std::error_code ec;
  fs::path parent = p.parent_path();
  fs::create_directories(parent, ec);
  FRDP_THROW_UNLESS(!ec, Str("cannot create directory '", parent.string(), "': ", ec.message()));
  final_ = p.string();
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
