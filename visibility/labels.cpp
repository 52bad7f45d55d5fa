#include "visibility/labels.h"

#include <algorithm>

namespace faisceau {
namespace {

// Unlit flags without trailing "on" lights, so equal shadows compare equal.
std::vector<bool> trimmed(std::vector<bool> unlit) {
  while (!unlit.empty() && !unlit.back()) unlit.pop_back();
  return unlit;
}

}  // namespace

// get() answers these labels without the index: they need no entry there.
LabelTable::LabelTable(std::size_t faces) : faces_(faces) {
  labels_.reserve(faces);
  for (std::size_t f = 0; f < faces; ++f) labels_.push_back({int(f), -1, PathEvent::eye, {}});
}

int LabelTable::get(const Label& label) {
  // The eye's own labels, asked for once per painted piece: no lookup.
  if (label.parent < 0 && label.event == PathEvent::eye && label.face >= 0 && std::size_t(label.face) < faces_ &&
      std::find(label.unlit.begin(), label.unlit.end(), true) == label.unlit.end())
    return label.face;
  Label l = label;
  l.unlit = trimmed(l.unlit);
  const Key key{l.face, l.parent, int(l.event), l.unlit};
  const auto it = index_.find(key);
  if (it != index_.end()) return it->second;
  labels_.push_back(std::move(l));
  index_.emplace(key, int(labels_.size() - 1));
  return int(labels_.size() - 1);
}

int LabelTable::base(int label) {
  const Label l = labels_[std::size_t(label)];
  return get({l.face, l.parent < 0 ? -1 : base(l.parent), l.event, {}});
}

int LabelTable::with_light_off(int label, int at, std::size_t light, std::size_t lights) {
  Label l = labels_[std::size_t(label)];
  if (base(label) == at) {
    if (light < l.unlit.size() && l.unlit[light]) return -1;
    l.unlit.resize(std::max(l.unlit.size(), lights), false);
    l.unlit[light] = true;
    return get(l);
  }
  if (l.parent < 0) return -1;
  const int parent = with_light_off(l.parent, at, light, lights);
  if (parent < 0) return -1;
  l.parent = parent;
  return get(l);
}

std::vector<int> LabelTable::chain(int label) const {
  std::vector<int> out;
  for (int l = label; l >= 0; l = labels_[std::size_t(l)].parent) out.push_back(l);
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace faisceau
