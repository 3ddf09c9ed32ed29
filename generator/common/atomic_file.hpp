// Reading input files, and writing a command's output files whole or not at all.
//
// The guarantee of an OutputSet (every command writes through one):
//
// 1. Nothing at a target changes until every file of the set is complete on disk. Each file is
//    written into a staging folder beside its target (so on the same file system, where a rename
//    moves it), and any error while writing (a full disk, a permission, a name taken by a folder)
//    removes what was staged and leaves every target as it was.
// 2. A target folder that does not exist yet is staged whole, as a hidden folder beside it
//    (`.NAME.flcgen-XXXXXX`), and renamed into place in one step: it appears complete or not at
//    all, even when the process is killed.
// 3. In a folder that exists, the set's files are renamed over their targets one by one; other
//    files in the folder are left alone. Before the first rename every old target is kept under a
//    hard link in the staging folder, so when a rename fails the files already replaced are put
//    back and the folder holds the old set again. The renames of a set take microseconds; only a
//    crash inside them (SIGKILL, power loss) can leave new files beside old ones, and a hidden
//    `.flcgen-XXXXXX` staging folder.
// 4. Refused before anything is written: a target that exists but is not a regular file (a
//    folder, a device such as /dev/full, a FIFO), whose rename would replace it, and a target
//    that is one of the command's input files (the same file by device and inode, however the
//    paths are spelt). A symbolic link to a regular file is written through: the file it points
//    at is replaced.
// 5. Folders created for a set that is then abandoned (an error, an exception) are removed again.
//
// Files are not flushed to stable storage (no fsync): after a power loss the file system decides
// which of the old and the new contents survive, as for any ordinary write.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace flcgen {

class OutputSet {
 public:
  OutputSet();
  virtual ~OutputSet();  // an uncommitted set is abandoned: staged files and created folders are removed
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // A file the command reads: a target that is this file is refused.
  void add_input(const std::string& path);

  // Checks that path may be written and prepares its staging folder, so that a bad target fails
  // before the work that computes its contents (tune checks its outputs before tuning).
  void reserve_file(const std::string& path);
  // Stages a file of the set. Throws std::runtime_error naming the path when it cannot.
  void add_file(const std::string& path, const std::string& contents);
  // The file a target is staged in, until commit(): `import` loads it back before committing.
  std::string staged_path(const std::string& path);

  // A folder filled by someone else (gnuplot): returns the staging folder, and every file that is
  // in it at commit() lands at the same relative path under `path`.
  std::string stage_folder(const std::string& path);

  // Moves every staged file into place, as described above; throws when it cannot, after putting
  // the old files back.
  void commit();

 protected:
  // The two system calls whose failure the guarantee is about, virtual so that a test can make
  // them fail (a full disk on the second file, a rename that fails halfway through a set).
  virtual int rename_entry(const char* from, const char* to);
  virtual long write_some(int fd, const char* data, unsigned long size);

 private:
  struct Stage;
  // Where the files of `folder` are written until commit(): its own stage, or a folder inside the
  // stage of a folder around it; made (with the stage) when `create`.
  std::string staging_of(const std::string& folder, bool create);
  Stage& new_stage(const std::string& folder);
  std::string checked_target(const std::string& path) const;
  void write_all(const std::string& file, const std::string& contents, const std::string& shown);
  void abandon() noexcept;

  std::vector<std::unique_ptr<Stage>> stages_;
  std::vector<std::pair<unsigned long, unsigned long>> inputs_;  // (device, inode)
  std::vector<std::string> reserved_;  // files reserved, as absolute paths
  std::vector<std::string> created_folders_;  // parents of new target folders, outermost first
  bool committed_ = false;
};

// One file as a set of one.
void write_file_atomically(const std::string& path, const std::string& contents);

// Creates the folder (and its parents) when missing.
void ensure_directory(const std::string& path);

// The whole of an input file. A folder or a device (/dev/zero would be read forever) is refused
// with a SpecError naming the path and what was expected; a pipe is read up to kMaxInputBytes.
std::string read_file(const std::string& path);
inline constexpr long kMaxInputBytes = 1L << 30;

// Throws a SpecError naming the path when it is not something read_file reads (a regular file or
// a pipe), for readers that open the file themselves.
void check_readable_file(const std::string& path);

}  // namespace flcgen
