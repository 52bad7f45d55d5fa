#include "gmap/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cerrno>
#include <climits>
#include <cstring>
#include <ext/stdio_filebuf.h>
#include <filesystem>
#include <mutex>
#include <sstream>

#include "gmap/diagnostics.h"
#include "gmap/input_file.h"

namespace faisceau {
namespace {

namespace fs = std::filesystem;

// Temporary files to remove if a signal ends the run: fixed storage, read
// by the handler (async-signal-safe: unlink only).
constexpr int kMaxPending = 64;
char pending_paths[kMaxPending][PATH_MAX];
volatile std::sig_atomic_t pending_used[kMaxPending];
constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP};
struct sigaction previous[sizeof kCleanupSignals / sizeof kCleanupSignals[0]];

void remove_pending_and_reraise(int sig) {
  for (int i = 0; i < kMaxPending; ++i)
    if (pending_used[i]) ::unlink(pending_paths[i]);
  for (std::size_t k = 0; k < sizeof kCleanupSignals / sizeof kCleanupSignals[0]; ++k)
    if (kCleanupSignals[k] == sig) ::sigaction(sig, &previous[k], nullptr);
  ::raise(sig);
}

void install_handlers_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction action {};
    action.sa_handler = remove_pending_and_reraise;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    for (std::size_t k = 0; k < sizeof kCleanupSignals / sizeof kCleanupSignals[0]; ++k)
      ::sigaction(kCleanupSignals[k], &action, &previous[k]);
    std::signal(SIGXFSZ, SIG_IGN);  // writes past the limit then fail with EFBIG
  });
}

int add_pending(const std::string& path) {
  for (int i = 0; i < kMaxPending; ++i)
    if (!pending_used[i] && path.size() < PATH_MAX) {
      std::memcpy(pending_paths[i], path.c_str(), path.size() + 1);
      pending_used[i] = 1;
      return i;
    }
  return -1;  // not covered by the handler (more than 64 at once, or too long)
}

void drop_pending(int slot) {
  if (slot >= 0) pending_used[slot] = 0;
}

// The file a path names, through symbolic links (the link is kept).
fs::path resolved(const std::string& path) {
  fs::path p(path);
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(p, ec)) return p;
    const fs::path to = fs::read_symlink(p, ec);
    if (ec) return p;
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  throw InputError(path, "cannot write: too many levels of symbolic links");
}

std::string error_text() { return std::strerror(errno); }

// One output in progress.
struct Pending {
  const OutputFile* file = nullptr;
  fs::path target;
  bool special = false;     // written directly, from `buffer`
  bool standard_output = false;  // "-"
  std::string temp;         // the temporary file, if not special
  int slot = -1;
  std::string buffer;
  bool renamed = false;
};

void write_temp(Pending& p) {
  const fs::path dir = p.target.parent_path().empty() ? fs::path(".") : p.target.parent_path();
  std::string name = (dir / ("." + p.target.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0 && errno == ENOENT) throw InputError(p.file->path, "cannot write: no folder " + dir.string());
  if (fd < 0) throw OutputError(p.file->path, "cannot write: " + error_text());
  p.temp = name;
  p.slot = add_pending(name);
  // The mode a new file would get (or the target's own), not mkstemp's 0600.
  struct stat st;
  mode_t mode;
  if (::stat(p.target.c_str(), &st) == 0) {
    mode = st.st_mode & 07777;
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  ::fchmod(fd, mode);
  __gnu_cxx::stdio_filebuf<char> buf(fd, std::ios::out | std::ios::binary);
  std::ostream out(&buf);
  p.file->write(out);
  out.flush();
  const bool written = bool(out);
  const int saved = errno;
  if (buf.close() == nullptr || !written) {
    errno = written ? errno : saved;
    throw OutputError(p.file->path, "cannot write: " + (errno ? error_text() : std::string("write failed")));
  }
}

void write_special(Pending& p) {
  const int fd = p.standard_output ? STDOUT_FILENO : ::open(p.target.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) throw OutputError(p.file->path, "cannot write: " + error_text());
  const char* const what = p.standard_output ? "standard output" : p.file->path.c_str();
  std::size_t done = 0;
  while (done < p.buffer.size()) {
    const ssize_t n = ::write(fd, p.buffer.data() + done, p.buffer.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = error_text();
      if (!p.standard_output) ::close(fd);
      throw OutputError(what, "cannot write: " + why);
    }
    done += std::size_t(n);
  }
  if (!p.standard_output && ::close(fd) != 0) throw OutputError(what, "cannot write: " + error_text());
}

}  // namespace

void write_files_atomically(const std::vector<OutputFile>& files) {
  install_handlers_once();
  std::vector<Pending> pending;
  for (const OutputFile& f : files) {
    Pending p;
    p.file = &f;
    if (f.path == "-") {
      if (files.size() > 1) throw InputError("-", "standard output takes one output, not " + std::to_string(files.size()));
      p.special = p.standard_output = true;
      pending.push_back(std::move(p));
      continue;
    }
    p.target = resolved(f.path);
    if (is_input_file(p.target.string()))
      throw InputError(f.path, "is an input of this run: not overwritten");
    struct stat st;
    if (::stat(p.target.c_str(), &st) == 0) {
      if (S_ISDIR(st.st_mode)) throw InputError(f.path, "cannot write: is a folder");
      p.special = !S_ISREG(st.st_mode);
    }
    pending.push_back(std::move(p));
  }
  try {
    for (Pending& p : pending) {
      if (p.special) {
        std::ostringstream out;
        p.file->write(out);
        p.buffer = out.str();
      } else {
        write_temp(p);
      }
    }
    for (Pending& p : pending) {
      if (p.special) {
        write_special(p);
        continue;
      }
      if (::rename(p.temp.c_str(), p.target.c_str()) != 0) throw OutputError(p.file->path, "cannot write: " + error_text());
      p.renamed = true;
      drop_pending(p.slot);
    }
  } catch (...) {
    for (Pending& p : pending) {
      if (!p.temp.empty()) ::unlink(p.renamed ? p.target.c_str() : p.temp.c_str());
      drop_pending(p.slot);
    }
    throw;
  }
}

}  // namespace faisceau
