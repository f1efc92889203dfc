#include "gransweep/run_outputs.hpp"

#include <filesystem>
#include <fstream>
#include <vector>

#include "gransweep/run_dir_names.hpp"
#include "gransweep/sha256.hpp"

namespace gransweep {
namespace {

namespace fs = std::filesystem;

// Empty when the file cannot be read.
std::string file_sha256(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  Sha256 sha;
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    sha.update(std::string_view(buffer.data(), static_cast<std::size_t>(in.gcount())));
  }
  return in.bad() ? std::string() : hex_digest(sha.finish());
}

bool is_output(const fs::path& p) {
  const std::string name = p.filename().string();
  return (p.extension() == ".h5" || p.extension() == ".xmf") && name != run_dir::kCheckpoint;
}

}  // namespace

nlohmann::json output_manifest(const std::string& dir) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file() || !is_output(entry.path())) continue;
    out[entry.path().filename().string()] = {{"bytes", entry.file_size()},
                                             {"sha256", file_sha256(entry.path())}};
  }
  return out;
}

std::string check_outputs(const std::string& dir, const nlohmann::json& manifest) {
  if (!manifest.is_object()) return "summary.json: \"outputs\" is not an object";
  for (const auto& [name, expected] : manifest.items()) {
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..") {
      return "summary.json lists an output file named \"" + name + "\" (not a file name)";
    }
    const fs::path path = fs::path(dir) / name;
    const auto bytes = expected.is_object() ? expected.value("bytes", std::uint64_t{0}) : 0;
    const std::string sha = expected.is_object() ? expected.value("sha256", "") : "";
    std::error_code ec;
    // Only a regular file of the run directory: not a symlink to elsewhere, not a FIFO.
    if (const auto st = fs::symlink_status(path, ec); !ec && !fs::is_regular_file(st)) {
      return name + " is not a regular file (a symlink, FIFO, device or directory)";
    }
    const auto size = fs::file_size(path, ec);
    if (ec) return name + " is missing: the run wrote it (" + std::to_string(bytes) + " bytes)";
    if (size != bytes) {
      return name + " is truncated or corrupt: " + std::to_string(size) + " bytes, the run wrote " +
             std::to_string(bytes);
    }
    const std::string got = file_sha256(path);
    if (got.empty()) return name + " cannot be read";
    if (got != sha) {
      return name + " is corrupt: its sha256 " + got.substr(0, 16) +
             "... differs from the one the run recorded (" + sha.substr(0, 16) + "...)";
    }
  }
  return {};
}

}  // namespace gransweep
