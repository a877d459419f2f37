// Outputs written whole or not at all (primgrasp/io.h): a temporary file renamed over a regular
// target, direct writes to a character device or FIFO, everything else refused.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>

#include "primgrasp/error.h"
#include "primgrasp/io.h"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;

const char* refused_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory";
  if (S_ISBLK(mode)) return "is a block device (refused: it would be overwritten raw)";
  if (S_ISSOCK(mode)) return "is a socket";
  return "is not a regular file, character device or FIFO";
}

std::size_t name_max(const fs::path& dir) {
  const long n = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  return n > 16 ? static_cast<std::size_t>(n) : 255;
}

}  // namespace

struct OutputFile::Impl {
  std::string path;    // as given, for messages
  std::string target;  // where the rename goes (a followed link's target)
  std::string temp;    // the temporary file; empty when written directly
  int fd = -1;
  bool direct = false;
  bool published = false;

  ~Impl() {
    if (fd >= 0) ::close(fd);
    if (!temp.empty() && !published) ::unlink(temp.c_str());
  }

  [[noreturn]] void fail(const std::string& reason) const {
    throw OutputError("cannot write '" + path + "': " + reason);
  }

  void open() {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) {
      if (errno != ENOENT) fail(std::strerror(errno));
      target = path;
      open_temp(nullptr);
      return;
    }
    target = path;
    if (S_ISLNK(st.st_mode)) {
      if (::stat(path.c_str(), &st) != 0) {
        fail(errno == ENOENT ? "a symbolic link to a missing file" : std::strerror(errno));
      }
      std::error_code ec;
      target = fs::canonical(path, ec).string();
      if (ec) fail(ec.message());
    }
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
      open_direct();
    } else if (S_ISREG(st.st_mode)) {
      open_temp(&st);
    } else {
      fail(refused_kind(st.st_mode));
    }
  }

  // O_NONBLOCK so that a FIFO without a reader fails (ENXIO) instead of waiting for one.
  void open_direct() {
    fd = ::open(target.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) fail(errno == ENXIO ? "a FIFO that no process reads" : std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !(S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))) {
      fail("changed while it was opened");
    }
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) fail(std::strerror(errno));
    direct = true;
  }

  // `existing` is the target's stat when it is a regular file: its mode (and owner) carry over.
  void open_temp(const struct stat* existing) {
    const fs::path t(target);
    fs::path dir = t.parent_path();
    if (dir.empty()) dir = ".";
    // "." + name + ".tmp" + "XXXXXX" within the file system's name limit.
    const std::string base = t.filename().string();
    const std::size_t room = name_max(dir) - 11;
    std::string tmpl = (dir / ("." + base.substr(0, room) + ".tmpXXXXXX")).string();
    fd = ::mkstemp(tmpl.data());
    if (fd < 0) {
      fail(errno == ENOENT ? "no such directory '" + dir.string() + "'" : std::strerror(errno));
    }
    temp = tmpl;
    if (existing != nullptr) {
      if (::fchown(fd, existing->st_uid, existing->st_gid) != 0) {
        // Not the owner (and not root): the file becomes ours, as any rewrite would make it.
      }
      if (::fchmod(fd, existing->st_mode & 07777) != 0) fail(std::strerror(errno));
    } else {
      const mode_t mask = ::umask(0);  // mkstemp creates 0600: give a new file the usual mode
      ::umask(mask);
      if (::fchmod(fd, 0666 & ~mask) != 0) fail(std::strerror(errno));
    }
  }

  void write(std::string_view bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (w < 0 && errno == EINTR) continue;
      if (w < 0) fail(std::strerror(errno));
      if (w == 0) fail("the device accepts no more bytes");
      done += static_cast<std::size_t>(w);
    }
  }

  // The data on disk and the descriptor closed; the target is not touched yet.
  void prepare() {
    if (!direct && ::fsync(fd) != 0) fail(std::strerror(errno));
    const int f = fd;
    fd = -1;
    if (::close(f) != 0) fail(std::strerror(errno));
  }

  void publish() {
    if (direct) {
      published = true;
      return;
    }
    if (::rename(temp.c_str(), target.c_str()) != 0) fail(std::strerror(errno));
    published = true;
    const fs::path dir = fs::path(target).parent_path();
    const int d = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (d >= 0) {  // the rename itself on disk; best effort
      (void)::fsync(d);
      ::close(d);
    }
  }
};

OutputFile::OutputFile(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  if (path.empty()) impl_->fail("empty path");
  impl_->open();
}

OutputFile::~OutputFile() = default;

void OutputFile::write(std::string_view bytes) {
  if (impl_->fd < 0) impl_->fail("written after commit");
  impl_->write(bytes);
}

void OutputFile::commit() {
  if (impl_->fd < 0) impl_->fail("committed twice");
  impl_->prepare();
  impl_->publish();
}

const std::string& OutputFile::path() const {
  return impl_->path;
}

void write_file_atomic(const std::string& path, const std::string& content) {
  OutputFile out(path);
  out.write(content);
  out.commit();
}

void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::unique_ptr<OutputFile>> outs;
  for (const auto& [path, content] : files) outs.push_back(std::make_unique<OutputFile>(path));
  // Regular files first, each flushed before any is renamed; devices and FIFOs (which cannot be
  // taken back) last.
  for (std::size_t i = 0; i < outs.size(); ++i) {
    if (!outs[i]->impl_->direct) outs[i]->write(files[i].second);
  }
  for (auto& o : outs) {
    if (!o->impl_->direct) o->impl_->prepare();
  }
  for (auto& o : outs) {
    if (!o->impl_->direct) o->impl_->publish();
  }
  for (std::size_t i = 0; i < outs.size(); ++i) {
    if (outs[i]->impl_->direct) {
      outs[i]->write(files[i].second);
      outs[i]->commit();
    }
  }
}

}  // namespace primgrasp
