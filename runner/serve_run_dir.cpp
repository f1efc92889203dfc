#include "serve_run_dir.hpp"

#include <sys/stat.h>

#include <algorithm>

#include "campaign_db.hpp"

namespace gransweep::runner {

namespace fs = std::filesystem;

namespace {

bool is_real_directory(const fs::path& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace

bool is_servable_name(const std::string& name) {
  if (name.empty() || name.size() > 128 || name.front() == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  });
}

std::optional<fs::path> served_run_dir(const std::string& db_path, const std::string& hash,
                                       const std::string& stored) {
  if (!is_job_hash(hash) || stored.empty()) return std::nullopt;
  const fs::path root = fs::absolute(fs::path(db_path + ".runs")).lexically_normal();
  const fs::path dir = resolve_run_dir(db_path, stored);
  if (dir != root / hash) return std::nullopt;
  if (!is_real_directory(root) || !is_real_directory(dir)) return std::nullopt;
  // The database's own directory may sit under a symlink (e.g. /home -> /data): what
  // must hold is that nothing between <db>.runs and the file is one.
  std::error_code ec;
  const fs::path real_root = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  const fs::path real_dir = fs::canonical(dir, ec);
  if (ec || real_dir != real_root / hash) return std::nullopt;
  return dir;
}

std::vector<RunDirEntry> servable_files(const fs::path& dir) {
  std::vector<RunDirEntry> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!is_servable_name(name)) continue;
    struct stat st {};
    if (::lstat(it->path().c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    out.push_back({name, static_cast<std::uintmax_t>(st.st_size)});
  }
  std::sort(out.begin(), out.end(),
            [](const RunDirEntry& a, const RunDirEntry& b) { return a.name < b.name; });
  return out;
}

bool is_servable_file(const fs::path& dir, const std::string& name) {
  if (!is_servable_name(name)) return false;
  struct stat st {};
  return ::lstat((dir / name).c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace gransweep::runner
