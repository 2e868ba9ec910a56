// SPDX-License-Identifier: Apache-2.0
#include "io/atomic_file.hpp"

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <utility>

#include <fcntl.h>
#include <unistd.h>

namespace hfpc::io {

namespace {

std::string system_error_text(int error_number) { return std::strerror(error_number); }

std::filesystem::path make_temp_path(const std::filesystem::path& final_path) {
  static std::atomic<unsigned> counter{0};
  std::string name(".");
  name += final_path.filename().string();
  name += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  return final_path.parent_path() / name;
}

void fsync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;  // best effort: the rename itself already happened
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path final_path, std::size_t buffer_bytes)
    : final_path_(std::move(final_path)), temp_path_(make_temp_path(final_path_)) {
  file_ = std::fopen(temp_path_.c_str(), "wb");
  if (file_ == nullptr)
    throw OutputError(final_path_.string() + ": cannot create temporary file " + temp_path_.string() + ": " +
                      system_error_text(errno));
  buffer_ = new char[buffer_bytes];
  std::setvbuf(file_, buffer_, _IOFBF, buffer_bytes);
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : final_path_(std::move(other.final_path_)),
      temp_path_(std::move(other.temp_path_)),
      file_(other.file_),
      buffer_(other.buffer_),
      write_failed_(other.write_failed_) {
  other.file_ = nullptr;
  other.buffer_ = nullptr;
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::write(std::string_view bytes) noexcept {
  if (file_ == nullptr) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) write_failed_ = true;
}

void AtomicFile::commit() {
  if (file_ == nullptr) throw OutputError(final_path_.string() + ": commit of a file that is not open");
  bool ok = !write_failed_ && std::fflush(file_) == 0;
  int error_number = errno;
  if (ok && ::fsync(::fileno(file_)) != 0) {
    ok = false;
    error_number = errno;
  }
  if (std::fclose(file_) != 0 && ok) {
    ok = false;
    error_number = errno;
  }
  file_ = nullptr;
  delete[] buffer_;
  buffer_ = nullptr;
  if (ok && std::rename(temp_path_.c_str(), final_path_.c_str()) != 0) {
    ok = false;
    error_number = errno;
  }
  if (!ok) {
    std::remove(temp_path_.c_str());
    throw OutputError(final_path_.string() + ": write failed: " + system_error_text(error_number));
  }
  fsync_directory(final_path_.parent_path());
}

void AtomicFile::discard() noexcept {
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
    std::remove(temp_path_.c_str());
  }
  delete[] buffer_;
  buffer_ = nullptr;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view contents) {
  AtomicFile file(path);
  file.write(contents);
  file.commit();
}

namespace {

/// The final name and the process of an AtomicFile's temporary ".<name>.tmp.<pid>.<n>"; empty name otherwise.
std::pair<std::string, long> temp_file_owner(const std::string& file_name) {
  const std::size_t tmp = file_name.rfind(".tmp.");
  if (file_name.size() < 2 || file_name[0] != '.' || tmp == std::string::npos || tmp < 2) return {"", 0};
  const std::string rest = file_name.substr(tmp + 5);
  const std::size_t dot = rest.find('.');
  if (dot == std::string::npos || dot == 0) return {"", 0};
  char* end = nullptr;
  const long pid = std::strtol(rest.c_str(), &end, 10);
  if (end != rest.c_str() + dot) return {"", 0};
  return {file_name.substr(1, tmp - 1), pid};
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

ClearedOutputs clear_outputs(const std::filesystem::path& dir, const std::vector<std::string>& own_names,
                             const std::vector<std::string>& known_names) {
  ClearedOutputs result;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return result;
  for (const std::filesystem::directory_entry& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const bool is_file = entry.is_regular_file(ec) || entry.is_symlink(ec);
    const auto [temp_of, pid] = temp_file_owner(name);
    const bool own_temp =
        is_file && contains(own_names, temp_of) && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
    if ((is_file && contains(own_names, name)) || own_temp) {
      if (!std::filesystem::remove(entry.path(), ec) && ec)
        throw OutputError(entry.path().string() + ": cannot remove an earlier output: " + ec.message());
      result.removed.push_back(entry.path());
    } else if (!contains(own_names, temp_of) && !contains(known_names, name) && !contains(own_names, name)) {
      result.foreign.push_back(entry.path());
    }
  }
  std::sort(result.removed.begin(), result.removed.end());
  std::sort(result.foreign.begin(), result.foreign.end());
  return result;
}

OutputDir::OutputDir(std::filesystem::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw OutputError(dir_.string() + ": cannot create output directory: " + ec.message());
  if (!std::filesystem::is_directory(dir_)) throw OutputError(dir_.string() + ": not a directory");
}

std::filesystem::path OutputDir::file(std::string_view name) const {
  const std::filesystem::path name_path(name);
  if (name.empty() || name_path.has_parent_path() || name == "." || name == "..")
    throw OutputError(dir_.string() + ": '" + std::string(name) + "' is not a plain file name");
  return dir_ / name_path;
}

AtomicFile OutputDir::open(std::string_view name, std::size_t buffer_bytes) const {
  return AtomicFile(file(name), buffer_bytes);
}

void OutputDir::write_text(std::string_view name, std::string_view contents) const {
  write_file_atomic(file(name), contents);
}

}  // namespace hfpc::io
