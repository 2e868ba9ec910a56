// SPDX-License-Identifier: Apache-2.0
#pragma once
// Atomic output: a file is written under a temporary name in its own directory, flushed, fsync'ed and renamed
// onto its final name on commit(), so readers see either the old file, nothing, or the complete new file.
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hfpc::io {

/// Errors creating, writing or committing output files (names the file and the system error).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file being written atomically. Not committed => the temporary file is removed by the destructor.
class AtomicFile {
 public:
  /// Opens "<dir>/.<name>.tmp.<pid>.<n>" for writing with a buffer of buffer_bytes.
  explicit AtomicFile(std::filesystem::path final_path, std::size_t buffer_bytes = 1 << 16);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;
  ~AtomicFile();

  /// Buffered write; never allocates. Write errors are reported by commit().
  void write(std::string_view bytes) noexcept;
  /// Flush + fsync + rename onto the final path + fsync of the directory. Throws OutputError.
  void commit();
  /// Drops the temporary file (also done by the destructor when not committed).
  void discard() noexcept;

  bool is_open() const { return file_ != nullptr; }
  const std::filesystem::path& final_path() const { return final_path_; }
  const std::filesystem::path& temp_path() const { return temp_path_; }

 private:
  std::filesystem::path final_path_;
  std::filesystem::path temp_path_;
  std::FILE* file_ = nullptr;
  char* buffer_ = nullptr;
  bool write_failed_ = false;
};

/// Writes a whole file atomically.
void write_file_atomic(const std::filesystem::path& path, std::string_view contents);

/// What clear_outputs() did to a directory.
struct ClearedOutputs {
  std::vector<std::filesystem::path> removed;  ///< own outputs of an earlier job
  std::vector<std::filesystem::path> foreign;  ///< left alone: neither own nor known
};

/// Before a job writes into dir: removes the files named in own_names and the temporary files an AtomicFile of
/// such a name left behind in a process that is gone (".<name>.tmp.<pid>.<n>"). Every other entry is left alone;
/// those not named in known_names either (another job's outputs) are returned as foreign, sorted. A missing dir
/// is empty. Throws OutputError when an own file cannot be removed.
ClearedOutputs clear_outputs(const std::filesystem::path& dir, const std::vector<std::string>& own_names,
                             const std::vector<std::string>& known_names = {});

/// An output directory (created with its parents on construction) whose files are all committed atomically.
class OutputDir {
 public:
  explicit OutputDir(std::filesystem::path dir);
  const std::filesystem::path& path() const { return dir_; }
  /// dir / name (name must be a plain file name, no directories).
  std::filesystem::path file(std::string_view name) const;
  /// Starts an atomic file in the directory; call commit() on it when complete.
  AtomicFile open(std::string_view name, std::size_t buffer_bytes = 1 << 16) const;
  void write_text(std::string_view name, std::string_view contents) const;

 private:
  std::filesystem::path dir_;
};

}  // namespace hfpc::io
