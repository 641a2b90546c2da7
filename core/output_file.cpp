#include "core/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <locale>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "core/options.hpp"

namespace tb {
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// The process's temporary files and staging folders, for remove_pending_outputs(). Allocated once
// and never destroyed, so an interrupt that arrives while static objects are being destroyed at exit
// still finds a valid mutex.
struct Pending {
  std::mutex mutex;
  std::vector<fs::path> files;
  std::vector<fs::path> dirs;
  unsigned long long counter = 0;
};

Pending& pending() {
  static Pending* p = new Pending;
  return *p;
}

void forget(std::vector<fs::path>& list, const fs::path& p) {
  for (auto it = list.begin(); it != list.end(); ++it) {
    if (*it == p) {
      list.erase(it);
      return;
    }
  }
}

// append() rather than "literal" + string: GCC 12 warns falsely (-Wrestrict) on the latter.
std::string quoted(const fs::path& p) { return std::string("'").append(p.string()).append("'"); }

// The folder a path lives in ("." for a bare file name).
fs::path folder_of(const fs::path& p) {
  const fs::path parent = p.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

// ".<name>.tmp-<pid>-<n>" next to `target`; the name part is cut so the result stays below NAME_MAX.
fs::path temp_name(const fs::path& target, const char* kind, unsigned long long n) {
  std::string name = target.filename().string();
  if (name.size() > 200) name.resize(200);
  return folder_of(target) / ("." + name + "." + kind + "-" + std::to_string(::getpid()) + "-" + std::to_string(n));
}

// Paths that are not files to replace: devices and the kernel's views of open files (/dev/stdout).
bool is_special_location(const fs::path& p) {
  std::error_code ec;
  const std::string a = fs::absolute(p, ec).lexically_normal().string();
  return !ec && (a.rfind("/dev/", 0) == 0 || a.rfind("/proc/", 0) == 0);
}

// Why a path cannot be opened for writing, in words that name the path and, for a missing or
// unwritable folder, the folder.
std::string open_error(const fs::path& path, int err) {
  const fs::path dir = folder_of(path);
  struct stat st {};
  if (err == ENOENT && ::stat(dir.c_str(), &st) != 0)
    return "cannot write " + quoted(path) + ": folder " + quoted(dir) + " does not exist";
  if (err == ENOTDIR) return "cannot write " + quoted(path) + ": " + quoted(dir) + " is not a folder";
  if (err == EACCES || err == EROFS || err == EPERM) {
    return "cannot write " + quoted(path) + ": folder " + quoted(dir) + " is not writable (" + std::strerror(err) + ")";
  }
  return "cannot write " + quoted(path) + ": " + std::strerror(err);
}

// The file a chain of symbolic links ends at (it may not exist yet: a dangling link is written
// through, as `>` in a shell does).
fs::path follow_symlinks(const fs::path& path) {
  fs::path p = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    std::error_code ec;
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) throw InputError("cannot write " + quoted(path) + ": cannot follow the symbolic link: " + ec.message());
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
  throw InputError("cannot write " + quoted(path) + ": too many levels of symbolic links");
}

void fsync_folder(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);  // best effort: makes the rename durable; the data are already synced
  ::close(fd);
}

// A streambuf over a file descriptor that remembers the first write error (errno), so the message can
// say why ("No space left on device") instead of only that the stream failed.
class FdBuf final : public std::streambuf {
 public:
  FdBuf() : buf_(1 << 16) { setp(buf_.data(), buf_.data() + buf_.size()); }
  void set_fd(int fd) { fd_ = fd; }
  int error() const { return err_; }
  bool flush_all() {
    if (err_) return false;
    const char* p = pbase();
    std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        err_ = w < 0 ? errno : EIO;
        return false;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    setp(buf_.data(), buf_.data() + buf_.size());
    return true;
  }

 protected:
  int_type overflow(int_type ch) override {
    if (!flush_all()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return flush_all() ? 0 : -1; }

 private:
  std::vector<char> buf_;
  int fd_ = -1;
  int err_ = 0;
};

}  // namespace

// -------------------------------------------------------------------------------------------------
// OutputFile

struct OutputFile::Impl {
  fs::path target;  // the file that is replaced (the symlink's target for a symlink)
  fs::path temp;    // empty when writing in place
  bool existed = false;
  mode_t mode = 0;  // of the existing file, kept by the new one
  int fd = -1;
  bool committed = false;
  FdBuf buf;
  std::ostream os{&buf};

  void discard() noexcept {
    if (fd >= 0) ::close(fd);
    fd = -1;
    if (!temp.empty()) {
      std::lock_guard<std::mutex> lock(pending().mutex);
      ::unlink(temp.c_str());
      forget(pending().files, temp);
      temp.clear();
    }
  }
};

OutputFile::OutputFile(fs::path path) : path_(std::move(path)), impl_(std::make_unique<Impl>()) {
  if (path_.empty()) throw InputError("cannot write a file with an empty name");
  Impl& m = *impl_;
  m.os.imbue(std::locale::classic());
  m.target = path_;
  bool in_place = is_special_location(path_);
  if (!in_place) {
    m.target = follow_symlinks(path_);
    struct stat st {};
    if (::stat(m.target.c_str(), &st) == 0) {
      if (S_ISDIR(st.st_mode)) throw InputError("cannot write " + quoted(path_) + ": it is a folder");
      if (S_ISREG(st.st_mode)) {
        m.existed = true;
        m.mode = st.st_mode & 07777;
      } else {
        in_place = true;  // a device or a FIFO: nothing to rename over
      }
    }
  }
  if (in_place) {
    m.fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (m.fd < 0) throw InputError(open_error(path_, errno));
  } else {
    while (m.fd < 0) {
      std::lock_guard<std::mutex> lock(pending().mutex);
      const fs::path t = temp_name(m.target, "tmp", ++pending().counter);
      m.fd = ::open(t.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (m.fd >= 0) {
        m.temp = t;
        pending().files.push_back(t);
      } else if (errno != EEXIST) {
        throw InputError(open_error(path_, errno));
      }
    }
  }
  m.buf.set_fd(m.fd);
}

OutputFile::~OutputFile() {
  if (impl_ && !impl_->committed) impl_->discard();
}

std::ostream& OutputFile::stream() { return impl_->os; }

void OutputFile::commit() {
  Impl& m = *impl_;
  if (m.committed || m.fd < 0) throw std::logic_error("OutputFile::commit called twice for '" + path_.string() + "'");
  const std::string consequence = m.temp.empty() ? std::string()
                                  : m.existed    ? " (the file was left unchanged)"
                                                 : " (the file was not created)";
  auto fail = [&](int err) {
    m.discard();
    throw InputError("cannot write " + quoted(path_) + ": " + std::strerror(err) + consequence);
  };
  if (!m.buf.flush_all()) fail(m.buf.error());
  if (!m.os) fail(EIO);  // a failure the buffer did not see (should not happen)
  if (!m.temp.empty()) {
    if (m.existed && ::fchmod(m.fd, m.mode) != 0) fail(errno);
    if (::fsync(m.fd) != 0 && errno != EINVAL) fail(errno);  // EINVAL: the file system cannot sync
  }
  const int fd = m.fd;
  m.fd = -1;
  if (::close(fd) != 0 && errno != EINTR) fail(errno);
  if (!m.temp.empty()) {
    std::lock_guard<std::mutex> lock(pending().mutex);
    if (::rename(m.temp.c_str(), m.target.c_str()) != 0) {
      const int err = errno;
      ::unlink(m.temp.c_str());
      forget(pending().files, m.temp);
      m.temp.clear();
      throw InputError("cannot write " + quoted(path_) + ": rename failed: " + std::strerror(err) + consequence);
    }
    forget(pending().files, m.temp);
    m.temp.clear();
  }
  m.committed = true;
  if (!m.existed) fsync_folder(folder_of(m.target));
}

void write_output_file(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  OutputFile f(path);
  write(f.stream());
  f.commit();
}

void write_text_file(const fs::path& path, std::string_view text) {
  OutputFile f(path);
  f.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
  f.commit();
}

void check_output_path(const fs::path& path) {
  if (path.empty()) throw InputError("cannot write a file with an empty name");
  if (is_special_location(path)) return;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw InputError("cannot write " + quoted(path) + ": it is a folder");
  const fs::path dir = folder_of(path);
  if (::stat(dir.c_str(), &st) != 0) throw InputError(open_error(path, ENOENT));
  if (!S_ISDIR(st.st_mode)) throw InputError(open_error(path, ENOTDIR));
  if (::access(dir.c_str(), W_OK | X_OK) != 0) throw InputError(open_error(path, errno));
}

void create_output_folder(const fs::path& dir) {
  std::error_code ec;
  {
    std::lock_guard<std::mutex> lock(pending().mutex);
    fs::create_directories(dir, ec);
  }
  if (ec) throw InputError("cannot create folder " + quoted(dir) + ": " + ec.message());
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw InputError("cannot create folder " + quoted(dir) + ": a file of that name is in the way");
}

// -------------------------------------------------------------------------------------------------
// StagedDirectory

StagedDirectory::StagedDirectory(fs::path final_dir) {
  if (final_dir.empty()) throw InputError("cannot write a folder with an empty name");
  fs::path f = final_dir.lexically_normal();
  if (f.filename().empty()) f = f.parent_path();  // "out/paper/" -> "out/paper"
  std::error_code ec;
  struct stat st {};
  const bool is_link = ::lstat(f.c_str(), &st) == 0 && S_ISLNK(st.st_mode);
  if (is_link || f.filename() == "." || f.filename() == ".." || f.filename().empty()) {
    f = fs::weakly_canonical(fs::absolute(f, ec), ec);
    if (ec) throw InputError("cannot write folder " + quoted(final_dir) + ": " + ec.message());
  }
  final_ = f;
  const fs::path parent = folder_of(final_);
  create_output_folder(parent);
  while (staging_.empty()) {
    std::lock_guard<std::mutex> lock(pending().mutex);
    const fs::path t = temp_name(final_, "tmp", ++pending().counter);
    if (::mkdir(t.c_str(), 0777) == 0) {
      staging_ = t;
      pending().dirs.push_back(t);
    } else if (errno != EEXIST) {
      throw InputError("cannot write folder " + quoted(final_) + ": cannot create its staging folder in " +
                       quoted(parent) + ": " + std::strerror(errno));
    }
  }
}

StagedDirectory::~StagedDirectory() {
  if (committed_ || staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  std::lock_guard<std::mutex> lock(pending().mutex);
  forget(pending().dirs, staging_);
}

void StagedDirectory::commit() {
  if (committed_) throw std::logic_error("StagedDirectory::commit called twice for '" + final_.string() + "'");
  fs::path old;  // where the earlier folder is after the swap (removed below)
  {
    std::lock_guard<std::mutex> lock(pending().mutex);
    struct stat st {};
    if (::lstat(final_.c_str(), &st) != 0) {
      if (::rename(staging_.c_str(), final_.c_str()) != 0) {
        throw InputError("cannot put the new folder in place of " + quoted(final_) + ": " + std::strerror(errno));
      }
    } else if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) == 0) {
      old = staging_;  // the exchange left the earlier folder under the staging name
    } else if (errno == EINVAL || errno == ENOSYS || errno == EOPNOTSUPP) {
      // No atomic exchange on this file system: move the earlier folder aside, then the new one in.
      // Between the two renames final_dir does not exist for an instant; it never holds a mix.
      old = temp_name(final_, "old", ++pending().counter);
      if (::rename(final_.c_str(), old.c_str()) != 0) {
        throw InputError("cannot move the earlier folder " + quoted(final_) + " aside: " + std::strerror(errno));
      }
      pending().dirs.push_back(old);
      if (::rename(staging_.c_str(), final_.c_str()) != 0) {
        const int err = errno;
        (void)::rename(old.c_str(), final_.c_str());
        forget(pending().dirs, old);
        throw InputError("cannot put the new folder in place of " + quoted(final_) + ": " + std::strerror(err));
      }
    } else {
      throw InputError("cannot put the new folder in place of " + quoted(final_) + ": " + std::strerror(errno));
    }
    if (old != staging_) forget(pending().dirs, staging_);
    committed_ = true;
  }
  fsync_folder(folder_of(final_));
  if (!old.empty()) {
    // Still registered, so an interrupt during this removal finishes it.
    std::error_code ec;
    fs::remove_all(old, ec);
    std::lock_guard<std::mutex> lock(pending().mutex);
    forget(pending().dirs, old);
  }
}

void create_held_file(const std::function<fs::path()>& create) {
  std::lock_guard<std::mutex> lock(pending().mutex);
  fs::path held = create();
  if (!held.empty()) pending().files.push_back(std::move(held));
}

void held_file_removed(const fs::path& path) noexcept {
  std::lock_guard<std::mutex> lock(pending().mutex);
  forget(pending().files, path);
}

void freeze_outputs() noexcept {
  pending().mutex.lock();  // never unlocked: the process ends soon after this
}

void remove_pending_outputs() noexcept {
  Pending& p = pending();  // the caller holds p.mutex (freeze_outputs)
  for (const auto& f : p.files) ::unlink(f.c_str());
  for (const auto& d : p.dirs) {
    std::error_code ec;
    fs::remove_all(d, ec);
  }
}

}  // namespace tb
