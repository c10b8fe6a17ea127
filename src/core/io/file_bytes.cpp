#include "core/io/file_bytes.h"

#include "core/errors.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fx {

namespace {
std::string os_error() { return std::strerror(errno); }

struct FileDescriptor {
  int fd = -1;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};
}  // namespace

std::string read_file_bytes(const std::string& path) {
  FileDescriptor f{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (f.fd < 0) throw IoError(path, "cannot open for reading: " + os_error());
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) throw IoError(path, "cannot stat: " + os_error());
  if (S_ISDIR(st.st_mode)) throw IoError(path, "is a directory, not a file");
  std::string data;
  data.resize(static_cast<std::size_t>(st.st_size));
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::read(f.fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(path, "read failed: " + os_error());
    }
    if (n == 0) break;  // file shrank while reading
    done += static_cast<std::size_t>(n);
  }
  data.resize(done);
  // Special files (pipes, /proc) report size 0: read them to the end.
  if (st.st_size == 0) {
    char buf[65536];
    for (;;) {
      const ssize_t n = ::read(f.fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw IoError(path, "read failed: " + os_error());
      if (n == 0) break;
      data.append(buf, static_cast<std::size_t>(n));
    }
  }
  return data;
}

void write_file_atomic(const std::string& path, std::string_view data, bool durable) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::random_device rd;
  const std::string tmp =
      (dir / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
              std::to_string(rd())))
          .string();
  FileDescriptor f{::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644)};
  if (f.fd < 0) throw IoError(path, "cannot create temporary file " + tmp + ": " + os_error());
  auto fail = [&](const std::string& what) {
    const std::string err = os_error();
    ::unlink(tmp.c_str());
    throw IoError(path, what + ": " + err);
  };
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(f.fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  if (durable && ::fsync(f.fd) != 0) fail("fsync failed");
  if (::close(f.fd) != 0) {
    f.fd = -1;
    fail("close failed");
  }
  f.fd = -1;
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename temporary file into place");
}

}  // namespace fx
