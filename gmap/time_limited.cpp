#include "gmap/time_limited.h"

#include <poll.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "gmap/diagnostics.h"

namespace faisceau {
namespace {

// What the child sends: a kind byte, then the result's bytes, or an
// error's place and message (each preceded by its length).
enum Kind : char { kResult = 'R', kInputError = 'I', kOutputError = 'O', kOther = 'X' };

void write_all(int fd, const std::string& bytes) {
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the parent has gone
    done += std::size_t(n);
  }
}

std::string framed(const std::string& s) {
  const std::uint64_t n = s.size();
  return std::string(reinterpret_cast<const char*>(&n), sizeof n) + s;
}

std::string unframe(const std::string& bytes, std::size_t& at) {
  std::uint64_t n = 0;
  if (bytes.size() - at < sizeof n) throw std::runtime_error("truncated message from a child process");
  std::memcpy(&n, bytes.data() + at, sizeof n);
  at += sizeof n;
  if (bytes.size() - at < n) throw std::runtime_error("truncated message from a child process");
  std::string s = bytes.substr(at, std::size_t(n));
  at += std::size_t(n);
  return s;
}

[[noreturn]] void run_child(const std::function<std::string()>& work, int fd) {
  std::string message;
  try {
    message = std::string(1, kResult) + work();
  } catch (const InputError& e) {
    message = std::string(1, kInputError) + framed(e.where()) + framed(e.what());
  } catch (const OutputError& e) {
    message = std::string(1, kOutputError) + framed(e.where()) + framed(e.what());
  } catch (const std::exception& e) {
    message = std::string(1, kOther) + framed("") + framed(e.what());
  }
  write_all(fd, message);
  ::close(fd);
  ::_exit(0);  // no atexit handlers, no destructors of the parent's objects
}

}  // namespace

std::optional<std::string> run_time_limited(const std::function<std::string()>& work, double seconds) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]), ::close(fds[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    run_child(work, fds[1]);
  }
  ::close(fds[1]);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  std::string bytes;
  char buffer[1 << 16];
  bool finished = false;
  while (!finished) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, int(std::min<long long>(left.count(), 1 << 30)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;  // the deadline is checked again
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) finished = true;  // end of file: the child is done
    else bytes.append(buffer, std::size_t(n));
  }
  ::close(fds[0]);
  if (!finished) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!finished) return std::nullopt;
  if (!WIFEXITED(status) || bytes.empty())
    throw std::runtime_error(WIFSIGNALED(status) ? "the child process died of signal " + std::to_string(WTERMSIG(status))
                                                 : std::string("the child process ended without a result"));
  std::size_t at = 1;
  switch (bytes[0]) {
    case kResult: return bytes.substr(1);
    case kInputError: {
      std::string where = unframe(bytes, at);
      throw InputError(where, unframe(bytes, at));
    }
    case kOutputError: {
      std::string where = unframe(bytes, at);
      throw OutputError(where, unframe(bytes, at));
    }
    default:
      unframe(bytes, at);
      throw std::runtime_error(unframe(bytes, at));
  }
}

}  // namespace faisceau
