// The byte-level fuzz targets (libFuzzer, scripts/fuzz.sh) and the corpus
// replay test share this: feed one input to one reader. A reader may
// refuse an input only with InputError; anything else (a crash, another
// exception, a hang) is a bug.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace faisceau::fuzz {

// "scene", "obj", "off", "ply", "stl", "map".
const std::vector<std::string>& targets();

// Reads `data` as `target`; returns whether it was accepted (false: an
// InputError). Other exceptions propagate.
bool feed(const std::string& target, const std::uint8_t* data, std::size_t size);

}  // namespace faisceau::fuzz
