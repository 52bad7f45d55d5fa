#include "gmap/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <mutex>
#include <set>
#include <utility>

#include "gmap/diagnostics.h"

namespace faisceau {
namespace {

using FileId = std::pair<dev_t, ino_t>;

std::mutex& inputs_mutex() {
  static std::mutex m;
  return m;
}
std::set<FileId>& inputs() {
  static std::set<FileId> all;
  return all;
}
bool remembering = false;  // guarded by inputs_mutex()

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "is a folder";
  if (S_ISFIFO(mode)) return "is a FIFO, not a regular file";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "is a device, not a regular file";
  if (S_ISSOCK(mode)) return "is a socket, not a regular file";
  return "is not a regular file";
}

std::string limit_text() { return std::to_string(kMaxInputBytes >> 20) + " MiB"; }

// Reads fd to its end, failing past the limit.
std::string read_all(int fd, const std::string& where, const std::string& what, std::size_t expected) {
  std::string data;
  data.reserve(expected);
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(where, "cannot read " + what + ": " + std::strerror(errno));
    }
    if (data.size() + std::size_t(got) > kMaxInputBytes)
      throw InputError(where, what + " larger than the " + limit_text() + " an input may have");
    data.append(buffer, std::size_t(got));
  }
  return data;
}

}  // namespace

std::string read_input_file(const std::string& path, const std::string& what, const std::string& display) {
  const std::string& where = display.empty() ? path : display;
  if (path == "-") return read_all(STDIN_FILENO, where, what, 0);
  // Non-blocking open: a FIFO with no writer would otherwise block here.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(where, "cannot open " + what + ": " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st;
  if (::fstat(fd, &st) != 0) throw InputError(where, "cannot open " + what + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputError(where, "cannot open " + what + ": " + kind_of(st.st_mode));
  if (std::size_t(st.st_size) > kMaxInputBytes)
    throw InputError(where, what + " larger than the " + limit_text() + " an input may have");
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  {
    const std::lock_guard<std::mutex> lock(inputs_mutex());
    if (remembering) inputs().insert({st.st_dev, st.st_ino});
  }
  return read_all(fd, where, what, std::size_t(st.st_size));
}

void remember_inputs() {
  const std::lock_guard<std::mutex> lock(inputs_mutex());
  remembering = true;
}

bool is_input_file(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return false;
  const std::lock_guard<std::mutex> lock(inputs_mutex());
  return inputs().count({st.st_dev, st.st_ino}) > 0;
}

}  // namespace faisceau
