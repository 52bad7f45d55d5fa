// What a part of the image map shows (its label): the scene face met, how
// the sight line got there (from the eye, or through the label of a mirror
// or a refracting face), and which lights it is in shadow from. Labels are
// made unique, so that equal paths have equal labels.
#pragma once

#include <cstddef>
#include <map>
#include <tuple>
#include <vector>

#include "gmap/map_data.h"

namespace faisceau {

struct Label {
  int face = -1;    // index in Scene::faces
  int parent = -1;  // the label this is seen through; -1: seen by the eye
  PathEvent event = PathEvent::eye;
  std::vector<bool> unlit;  // per light: in shadow (empty: every light on)
};

class LabelTable {
 public:
  // Label f is face f seen by the eye with every light on.
  explicit LabelTable(std::size_t faces);

  int get(const Label& label);
  const Label& operator[](int label) const { return labels_[std::size_t(label)]; }
  std::size_t size() const { return labels_.size(); }

  // The same path with every light on.
  int base(int label);
  // `label` with light `light` turned off at the element of its path whose
  // base is `at`; -1 when `at` is not on its path or that light is already off.
  int with_light_off(int label, int at, std::size_t light, std::size_t lights);
  // The labels of its path, from the eye outwards.
  std::vector<int> chain(int label) const;

 private:
  using Key = std::tuple<int, int, int, std::vector<bool>>;
  std::vector<Label> labels_;
  std::map<Key, int> index_;
  std::size_t faces_ = 0;  // labels 0 .. faces_-1: face f seen by the eye
};

}  // namespace faisceau
