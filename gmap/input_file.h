// Input files (scenes, meshes, maps) read whole, safely: a path must name a
// regular file (checked on the opened descriptor, so a FIFO, a device or a
// symbolic link to one is refused without blocking or reading it), "-" is
// standard input, and no input is read beyond kMaxInputBytes. Once
// remember_inputs() is called (the CLI does), every file read is
// remembered, and an output path naming one is refused
// (write_file_atomically).
#pragma once

#include <cstddef>
#include <string>

namespace faisceau {

// 1 GiB: an 89k-triangle ASCII mesh is about 6 MB, a map of a million
// regions about 400 MB.
constexpr std::size_t kMaxInputBytes = std::size_t(1) << 30;

// The bytes of `path` ("-": standard input). Throws InputError naming
// `display` (the path when empty): cannot open, not a regular file, over
// the limit, or a read error. `what` says what the file is ("scene file").
std::string read_input_file(const std::string& path, const std::string& what, const std::string& display = "");

void remember_inputs();

// Was the file `path` resolves to (device and inode, through symbolic
// links) read as an input by this process?
bool is_input_file(const std::string& path);

}  // namespace faisceau
