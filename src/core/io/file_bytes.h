// facexfer — whole-file reads and atomic (temp file + rename) writes.
#pragma once

#include <string>
#include <string_view>

namespace fx {

//! The file name's extension with its dot, in lower case (".obj"); "" without one.
std::string lower_extension(const std::string& path);

//! Reads a whole file into memory. Throws IoError naming the file when it cannot be read.
std::string read_file_bytes(const std::string& path);

//! Writes `data` to `path` atomically: the bytes go to a temporary file in the same folder, which
//! is flushed and then renamed over `path`. A crash or an error leaves either the old file or
//! none, never a partial one — also after `kill -9`. `durable` adds an fsync before the rename so
//! the content also survives a power loss (slower: one disk flush per file). Throws IoError
//! naming `path` when the temporary file cannot be made, written, flushed or renamed.
void write_file_atomic(const std::string& path, std::string_view data, bool durable = false);

}  // namespace fx

namespace fx {

//! A folder written in full before it appears: files go into a hidden staging folder beside
//! `final_dir` (".<name>.partial.<host>.<pid>.<n>"), and `publish()` renames it into place, replacing an
//! earlier `final_dir` only if `replaceable(final_dir)` allows it. Until then (crash, exception,
//! `kill -9`) `final_dir` is untouched; an abandoned staging folder is removed by the destructor
//! or, after a kill, by `remove_stale_staging` on the next run.
class StagedFolder {
public:
  //! Creates `final_dir`'s parent folders and the staging folder. Throws IoError when either
  //! cannot be made.
  explicit StagedFolder(const std::string& final_dir);
  //! Removes the staging folder unless published (best effort, never throws).
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  //! The staging folder to write into.
  const std::string& path() const { return staging_; }
  //! Renames the staging folder to `final_dir`; an existing `final_dir` is moved aside first and
  //! removed after, restored when the rename fails. Throws IoError when `final_dir` exists and
  //! `replaceable` is null or says no, or a rename fails.
  void publish(bool (*replaceable)(const std::string& dir));

private:
  std::string final_;
  std::string staging_;
  bool published_ = false;
};

//! Removes staging folders left in `parent` by killed runs: those made on this machine by a
//! process that is gone, and those of other machines untouched for an hour. Returns how many were
//! removed (0 when `parent` is not a folder). Throws nothing.
int remove_stale_staging(const std::string& parent);

}  // namespace fx
