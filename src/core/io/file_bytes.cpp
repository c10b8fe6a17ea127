#include "core/io/file_bytes.h"

#include "core/errors.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>

#include <signal.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fx {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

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
      (dir / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(rd())))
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

namespace fx {

namespace fs = std::filesystem;

namespace {
std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "host";
  std::string h(buf);
  for (char& c : h)
    if (c == '.' || c == '/') c = '_';
  return h;
}
}  // namespace

StagedFolder::StagedFolder(const std::string& final_dir) : final_(final_dir) {
  fs::path target = fs::path(final_dir).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  final_ = target.string();
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw IoError(parent.string(), "cannot create folder: " + ec.message());
  std::random_device rd;
  staging_ = (parent / ("." + target.filename().string() + ".partial." + host_name() + "." + std::to_string(::getpid()) +
                        "." + std::to_string(rd())))
                 .string();
  if (!fs::create_directory(staging_, ec) || ec) throw IoError(staging_, "cannot create staging folder: " + ec.message());
}

StagedFolder::~StagedFolder() {
  if (published_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // best effort: a leftover is cleaned by the next run
}

void StagedFolder::publish(bool (*replaceable)(const std::string& dir)) {
  std::error_code ec;
  if (fs::exists(final_, ec)) {
    if (!replaceable || !replaceable(final_))
      throw IoError(final_, "exists and is not an earlier output of this tool; not replacing it");
    // Move the old folder aside first: a rename over a non-empty folder is not allowed.
    const std::string old = staging_ + ".old";
    fs::rename(final_, old, ec);
    if (ec) throw IoError(final_, "cannot move the earlier output aside: " + ec.message());
    fs::rename(staging_, final_, ec);
    if (ec) {
      std::error_code restore;
      fs::rename(old, final_, restore);
      throw IoError(final_, "cannot publish the new output: " + ec.message());
    }
    fs::remove_all(old, ec);
  } else {
    fs::rename(staging_, final_, ec);
    if (ec) throw IoError(final_, "cannot publish the new output: " + ec.message());
  }
  published_ = true;
}

int remove_stale_staging(const std::string& parent) {
  std::error_code ec;
  int removed = 0;
  if (!fs::is_directory(parent, ec)) return 0;
  const std::string here = ".partial." + host_name() + ".";
  const auto now = fs::file_time_type::clock::now();
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    const auto at = name.find(".partial.");
    if (name.size() < 2 || name[0] != '.' || at == std::string::npos || !e.is_directory(ec)) continue;
    bool stale = false;
    if (name.compare(at, here.size(), here) == 0) {
      // Made on this machine: stale when its process is gone.
      const int pid = std::atoi(name.c_str() + at + here.size());
      stale = pid > 0 && ::kill(pid, 0) != 0 && errno == ESRCH;
    } else {
      // Another machine (a shard on shared storage): stale only when untouched for an hour.
      const auto age = now - fs::last_write_time(e.path(), ec);
      stale = !ec && age > std::chrono::hours(1);
    }
    if (stale) {
      fs::remove_all(e.path(), ec);
      if (!ec) ++removed;
    }
  }
  return removed;
}

}  // namespace fx
