// Work that might never finish, run under a time limit: CGAL 5.5's
// corefinement can loop for ever on operands that touch exactly (a hole
// tangent to a face), and the program must report that instead of hanging.
// The work runs in a forked child process, which the parent kills when the
// time is up.
#pragma once

#include <functional>
#include <optional>
#include <string>

namespace faisceau {

// Runs `work` in a child process and returns the bytes it returned, or
// nullopt if it has not finished after `seconds` of wall time (the child
// is then killed). An InputError or OutputError thrown by `work` is thrown
// here again, as itself; another exception as std::runtime_error with its
// message; a child that dies (a crash) throws std::runtime_error.
// Call it before starting threads of one's own (fork copies only the
// calling thread).
std::optional<std::string> run_time_limited(const std::function<std::string()>& work, double seconds);

}  // namespace faisceau
