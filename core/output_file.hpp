#pragma once
// Writing output files so that nothing is ever half-written or lost (docs/robustness.md).
//
// OutputFile writes to a temporary file in the same folder (".<name>.tmp-<pid>-<n>"), and commit()
// flushes it, checks every write, fsyncs it (write errors of network and delayed-allocation file
// systems surface only at fsync or close, and a rename that reaches the disk before the data would
// leave an empty file after a power cut), closes it and renames it over the final name in one step. A
// reader therefore sees the previous file or the complete new one, never a partial one. On any error
// the temporary file is removed, the message names the file and the system's reason, and the previous
// content of the file is unchanged. A file that is not committed (an exception, an early return) is
// removed by the destructor.
//
// Files that cannot be replaced by a rename are written in place, with the same error checks:
// character devices and FIFOs (/dev/null, /dev/full, a named pipe) and any path under /dev or /proc
// (/dev/stdout). A symlink is followed: its target is replaced, the link is kept.
//
// StagedDirectory does the same for a whole folder (`tunebench paper --out DIR`): everything is
// written into a fresh sibling folder, which commit() swaps in for DIR in one step, so DIR holds the
// earlier complete run or the new complete run, never a mix.
//
// Every temporary file and staging folder of the process is registered, so that an interrupt
// (bench/common/interrupt.hpp) can remove them all (freeze_outputs, remove_pending_outputs) before the
// process exits.
// Errors are tb::InputError (exit status 2): the output the user asked for cannot be written.

#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>

namespace tb {

class OutputFile {
 public:
  /// Creates the temporary file next to `path`. InputError naming `path` when its folder does not
  /// exist or is not writable, or when `path` is a folder.
  explicit OutputFile(std::filesystem::path path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// The stream to write to (classic "C" locale, so numbers never depend on the user's locale).
  std::ostream& stream();
  /// The final path, as given.
  const std::filesystem::path& path() const { return path_; }
  /// Flushes, checks, fsyncs, closes and renames into place. InputError naming the file and the reason
  /// (e.g. "No space left on device", "File too large") on any failure; the temporary file is then
  /// removed and the previous file at `path` is unchanged. Call once.
  void commit();

 private:
  struct Impl;
  std::filesystem::path path_;
  std::unique_ptr<Impl> impl_;
};

/// Writes `text` to `path` through an OutputFile.
void write_text_file(const std::filesystem::path& path, std::string_view text);
/// Writes to `path` through an OutputFile: `write` fills the stream, then it is committed.
void write_output_file(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

/// Checks, before a long computation, that `path` could be written: its folder exists and is writable
/// and `path` is not a folder. InputError naming the path otherwise. (The write itself is still checked.)
void check_output_path(const std::filesystem::path& path);

/// Creates `dir` and its missing parents (std::filesystem::create_directories) under the lock that
/// freeze_outputs() takes, so that no folder appears inside a staging folder while an interrupt
/// removes it. Every output folder is created through this. InputError naming the folder otherwise.
void create_output_folder(const std::filesystem::path& dir);

class StagedDirectory {
 public:
  /// Creates the parent of `final_dir` if needed and a fresh, empty staging folder next to it
  /// (".<name>.tmp-<pid>-<n>"). InputError naming the folder when that is not possible.
  explicit StagedDirectory(std::filesystem::path final_dir);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  /// The staging folder: write everything here.
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  /// Puts the staging folder in place of final_dir: an atomic exchange (Linux renameat2
  /// RENAME_EXCHANGE) when final_dir exists, else a rename; then removes the earlier folder. The
  /// caller decides beforehand whether final_dir may be replaced. Call once.
  void commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

/// A file this process creates, holds for a while and removes itself (a run's claim in a run store,
/// bench/runner/run_store.hpp). create_held_file() runs `create` (which makes the file, possibly in
/// several steps: a claim is written under a staged name, linked to its own, the staged name removed)
/// with the registry locked, so that an interrupt (freeze_outputs) waits until it has returned and never
/// finds a step half done, then holds the path it returns (none when empty), so that an interrupt
/// removes it too (remove_pending_outputs); `create` must not call the other functions of this file.
/// held_file_removed() before the process removes the file.
void create_held_file(const std::function<std::filesystem::path()>& create);
void held_file_removed(const std::filesystem::path& path) noexcept;

/// For the interrupt handler, which ends the process (_exit) afterwards:
/// freeze_outputs() blocks, for the rest of the process's life, every creation and commit of an output
/// file or folder (a thread that tries waits for good); remove_pending_outputs(), called after it,
/// removes every temporary file and staging folder not yet committed. Between the two the handler
/// stops child processes, so that none writes into a folder being removed and no commit slips in.
void freeze_outputs() noexcept;
void remove_pending_outputs() noexcept;

}  // namespace tb
