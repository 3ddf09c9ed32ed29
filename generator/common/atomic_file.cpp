#include "common/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "spec/source_location.hpp"

namespace flcgen {
namespace {

namespace fs = std::filesystem;

std::string error_text() { return std::strerror(errno); }

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISREG(mode)) return "a file";
  return "not a regular file";
}

// The folder as an absolute path without a trailing separator, so that "out", "./out" and
// "out/" name one stage.
fs::path normal_folder(const std::string& folder) {
  fs::path path = fs::absolute(folder.empty() ? "." : folder).lexically_normal();
  if (!path.has_filename() && path.has_parent_path() && path != path.root_path()) path = path.parent_path();
  return path;
}

fs::path make_temp_folder(const fs::path& pattern, const std::string& shown) {
  std::string name = pattern.string();
  if (!mkdtemp(name.data())) throw std::runtime_error(shown + ": cannot write here: " + error_text());
  return name;
}

// Throws unless `folder` is a folder or can be made one: its nearest existing ancestor (walked as
// the user spelt the path, so that the message names what they typed) must be a folder.
void check_creatable(const std::string& folder) {
  for (fs::path path = fs::path(folder).lexically_normal(); !path.empty(); path = path.parent_path()) {
    struct stat st;
    if (::stat(path.c_str(), &st) == 0) {
      if (S_ISDIR(st.st_mode)) return;
      if (path == fs::path(folder).lexically_normal())
        throw std::runtime_error(folder + ": is " + std::string(kind_of(st.st_mode)) + ", not a folder");
      throw std::runtime_error(folder + ": cannot create the folder: " + path.string() + " is " + kind_of(st.st_mode) +
                               ", not a folder");
    }
    if (errno != ENOENT && errno != ENOTDIR) throw std::runtime_error(path.string() + ": " + error_text());
    if (path == path.root_path() || !path.has_relative_path()) return;
  }
}

}  // namespace

void OutputSet::write_all(const std::string& file, const std::string& contents, const std::string& shown) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == EEXIST) throw std::runtime_error(shown + ": named for two outputs of the command");
    throw std::runtime_error(shown + ": cannot write: " + error_text());
  }
  size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = write_some(fd, contents.data() + written, contents.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string reason = error_text();
      ::close(fd);
      ::unlink(file.c_str());  // a partial file is never committed, whatever the caller does next
      throw std::runtime_error(shown + ": write failed: " + reason);
    }
    written += static_cast<size_t>(n);
  }
  // Mode 0644 whatever the umask, as outputs always were: the same input gives the same files.
  if (::fchmod(fd, 0644) != 0 || ::close(fd) != 0) {
    const std::string reason = error_text();
    ::unlink(file.c_str());
    throw std::runtime_error(shown + ": write failed: " + reason);
  }
}

struct OutputSet::Stage {
  fs::path target;   // the folder the files land in
  fs::path staging;  // where they are written until commit()
  bool new_folder;   // the target did not exist: staging is renamed to it whole
};

OutputSet::OutputSet() = default;

OutputSet::~OutputSet() {
  if (!committed_) abandon();
}

void OutputSet::add_input(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) == 0) inputs_.emplace_back(st.st_dev, st.st_ino);
}

// The path to write for a target: itself, or the regular file a symbolic link points at.
std::string OutputSet::checked_target(const std::string& path) const {
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return path;
    if (errno == ENOTDIR) throw std::runtime_error(path + ": cannot write: a folder on the path is a file");
    throw std::runtime_error(path + ": cannot write: " + error_text());
  }
  std::string resolved = path;
  if (S_ISLNK(st.st_mode)) {
    if (::stat(path.c_str(), &st) != 0)
      throw std::runtime_error(path + ": cannot write through a symbolic link to nothing (" + error_text() + ")");
    resolved = fs::canonical(path).string();
  }
  if (!S_ISREG(st.st_mode))
    throw std::runtime_error(path + ": cannot write an output over " + std::string(kind_of(st.st_mode)) +
                             " (expected a regular file, or a path that does not exist yet)");
  for (const auto& [device, inode] : inputs_)
    if (device == st.st_dev && inode == st.st_ino)
      throw std::runtime_error(path + ": is an input of this command; write the output to another file");
  return resolved;
}

std::string OutputSet::staging_of(const std::string& folder, bool create) {
  const fs::path target = normal_folder(folder);
  // The innermost stage whose folder is this one or holds it.
  const Stage* holder = nullptr;
  fs::path inside;
  for (const auto& stage : stages_) {
    const fs::path relative = target.lexically_relative(stage->target);
    if (relative.empty() || *relative.begin() == "..") continue;
    if (!holder || stage->target.string().size() > holder->target.string().size()) {
      holder = stage.get();
      inside = relative;
    }
  }
  if (holder) {
    fs::path staged = (holder->staging / inside).lexically_normal();
    if (!staged.has_filename()) staged = staged.parent_path();  // "staging/." is the staging folder
    if (create) {
      if (!holder->new_folder) check_creatable(folder);  // made at commit(): fail now, not then
      fs::create_directories(staged);
    }
    return staged.string();
  }
  if (!create) throw std::logic_error(folder + ": not staged");
  // A folder around one staged already is a stage of its own: the inner stage made it, so it
  // exists, and each stage commits its own files.
  return new_stage(folder).staging.string();
}

OutputSet::Stage& OutputSet::new_stage(const std::string& folder) {
  check_creatable(folder);
  const fs::path target = normal_folder(folder);
  auto stage = std::make_unique<Stage>();
  stage->target = target;
  struct stat st;
  if (::stat(target.c_str(), &st) == 0) {
    stage->staging = make_temp_folder(target / ".flcgen-XXXXXX", folder);
    stage->new_folder = false;
  } else {
    // The missing parents are made now (kept on success, removed when the set is abandoned); the
    // folder itself is staged beside where it will be.
    std::vector<fs::path> missing;
    for (fs::path parent = target.parent_path(); ::stat(parent.c_str(), &st) != 0; parent = parent.parent_path())
      missing.push_back(parent);
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
      if (::mkdir(it->c_str(), 0755) != 0)
        throw std::runtime_error(folder + ": cannot create the folder " + it->string() + ": " + error_text());
      created_folders_.push_back(it->string());
    }
    stage->staging =
        make_temp_folder(target.parent_path() / ("." + target.filename().string() + ".flcgen-XXXXXX"), folder);
    stage->new_folder = true;
    ::chmod(stage->staging.c_str(), 0755);  // mkdtemp's 0700 would become the new folder's mode
  }
  stages_.push_back(std::move(stage));
  return *stages_.back();
}

void OutputSet::reserve_file(const std::string& path) {
  const fs::path target = checked_target(path);
  const std::string key = normal_folder(target.string()).string();
  if (std::find(reserved_.begin(), reserved_.end(), key) != reserved_.end())
    throw std::runtime_error(path + ": named for two outputs of the command");
  reserved_.push_back(key);
  staging_of(target.has_parent_path() ? target.parent_path().string() : ".", true);
}

std::string OutputSet::staged_path(const std::string& path) {
  const fs::path target = checked_target(path);
  const std::string folder = staging_of(target.has_parent_path() ? target.parent_path().string() : ".", false);
  return (fs::path(folder) / target.filename()).string();
}

void OutputSet::add_file(const std::string& path, const std::string& contents) {
  if (committed_) throw std::logic_error("OutputSet: add_file after commit");
  const fs::path target = checked_target(path);
  if (!target.has_filename()) throw std::runtime_error(path + ": expected a file name, not a folder");
  const std::string folder = staging_of(target.has_parent_path() ? target.parent_path().string() : ".", true);
  write_all((fs::path(folder) / target.filename()).string(), contents, path);
}

std::string OutputSet::stage_folder(const std::string& path) {
  if (committed_) throw std::logic_error("OutputSet: stage_folder after commit");
  return staging_of(path, true);
}

void OutputSet::commit() {
  if (committed_) throw std::logic_error("OutputSet: commit twice");
  struct Move {
    fs::path from, to;
    fs::path backup;  // the old target under a second name; empty when there was none
  };
  std::vector<Move> moves;  // whole new folders first, then files into existing folders

  // Plan and check; nothing outside the staging folders changes here.
  for (const auto& stage : stages_)
    if (stage->new_folder) {
      struct stat st;
      if (::lstat(stage->target.c_str(), &st) == 0)
        throw std::runtime_error(stage->target.string() + ": appeared while the outputs were written; nothing written");
      moves.push_back({stage->staging, stage->target, {}});
    }
  for (const auto& stage : stages_) {
    if (stage->new_folder) continue;
    std::vector<fs::path> files;
    for (const fs::directory_entry& entry : fs::recursive_directory_iterator(stage->staging))
      if (!entry.is_directory()) files.push_back(entry.path().lexically_relative(stage->staging));
    std::sort(files.begin(), files.end());
    const fs::path backups = stage->staging / ".flcgen-old";
    for (const fs::path& relative : files) {
      Move move{stage->staging / relative, checked_target((stage->target / relative).string()), {}};
      // A hard link keeps the old file while the new one is renamed over it, so a later failure
      // can put it back.
      if (fs::exists(move.to)) {
        move.backup = backups / relative;
        fs::create_directories(move.backup.parent_path());
        if (::link(move.to.c_str(), move.backup.c_str()) != 0)
          throw std::runtime_error(move.to.string() + ": cannot keep the old file while replacing it: " + error_text());
      }
      moves.push_back(move);
    }
  }

  std::vector<fs::path> made;  // subfolders created inside existing target folders, outermost first
  std::string failure;
  size_t done = 0;
  for (; done < moves.size() && failure.empty(); ++done) {
    const Move& move = moves[done];
    std::vector<fs::path> missing;
    for (fs::path parent = move.to.parent_path(); !fs::exists(parent); parent = parent.parent_path())
      missing.push_back(parent);
    for (auto it = missing.rbegin(); it != missing.rend() && failure.empty(); ++it) {
      if (::mkdir(it->c_str(), 0755) == 0)
        made.push_back(*it);
      else
        failure = it->string() + ": cannot create the folder: " + error_text();
    }
    if (failure.empty() && rename_entry(move.from.c_str(), move.to.c_str()) != 0)
      failure = move.to.string() + ": cannot move the written file into place: " + error_text();
    if (!failure.empty()) break;
  }
  if (failure.empty()) {
    committed_ = true;
    std::error_code ignored;
    for (const auto& stage : stages_)
      if (!stage->new_folder) fs::remove_all(stage->staging, ignored);
    return;
  }

  // Put back what was replaced, newest first; the new files go back into staging, which
  // abandon() removes.
  std::string not_restored;
  while (done-- > 0) {
    const Move& move = moves[done];
    const bool ok = move.backup.empty() ? std::rename(move.to.c_str(), move.from.c_str()) == 0
                                        : std::rename(move.backup.c_str(), move.to.c_str()) == 0;
    if (!ok) not_restored += " " + move.to.string();
  }
  for (auto it = made.rbegin(); it != made.rend(); ++it) ::rmdir(it->c_str());
  throw std::runtime_error(failure + (not_restored.empty() ? "; nothing written, the old files are in place"
                                                           : "; could not put back the old" + not_restored));
}

int OutputSet::rename_entry(const char* from, const char* to) { return std::rename(from, to); }

long OutputSet::write_some(int fd, const char* data, unsigned long size) { return ::write(fd, data, size); }

void OutputSet::abandon() noexcept {
  std::error_code ignored;
  for (const auto& stage : stages_) fs::remove_all(stage->staging, ignored);
  for (auto it = created_folders_.rbegin(); it != created_folders_.rend(); ++it) ::rmdir(it->c_str());
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  OutputSet set;
  set.add_file(path, contents);
  set.commit();
}

void ensure_directory(const std::string& path) {
  std::error_code error;
  std::filesystem::create_directories(path, error);
  if (error) throw std::runtime_error(path + ": cannot create folder: " + error.message());
}

void check_readable_file(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throw SpecError({path, 0, 0}, "cannot open file: " + error_text());
  if (S_ISDIR(st.st_mode)) throw SpecError({path, 0, 0}, "is a folder; expected a file");
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode))
    throw SpecError({path, 0, 0}, std::string("is ") + kind_of(st.st_mode) + "; expected a regular file");
}

std::string read_file(const std::string& path) {
  check_readable_file(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw SpecError({path, 0, 0}, "cannot open file: " + error_text());
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string reason = error_text();
      ::close(fd);
      throw SpecError({path, 0, 0}, "cannot read file: " + reason);
    }
    if (n == 0) break;
    if (static_cast<long>(text.size()) + n > kMaxInputBytes) {
      ::close(fd);
      throw SpecError({path, 0, 0}, "larger than " + std::to_string(kMaxInputBytes >> 20) +
                                        " MiB; expected a controller, scenario or points file");
    }
    text.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  return text;
}

}  // namespace flcgen
