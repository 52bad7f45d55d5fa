// The pipeline's kernel (issue 6, item 4). `exact` is the contract's: every
// screen point and depth comparison is the exact value. `fast` is outside
// the contract (Epick's idea): exact predicates on inexact constructions,
// rounded to doubles (visibility/constructions.h). No CGAL here.
#pragma once

#include <optional>
#include <string>

namespace faisceau {

enum class Kernel { exact, fast };

// "exact" or "fast"; nothing for any other name.
inline std::optional<Kernel> kernel_named(const std::string& name) {
  if (name == "exact") return Kernel::exact;
  if (name == "fast") return Kernel::fast;
  return std::nullopt;
}

}  // namespace faisceau
