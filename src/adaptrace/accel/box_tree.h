#pragma once
// A bounding-volume hierarchy over axis-aligned boxes, for the volume queries of
// `--shadows auto` (Accelerator::MayBlock): Embree's point queries only know spheres, and a
// point-to-light pyramid is thin, so its bounding sphere takes in much that the pyramid's
// own planes rule out at once. Here the caller's test decides which boxes a query enters.

#include <adaptrace/util/vecmath.h>

#include <cstdint>
#include <vector>

namespace adaptrace {

struct Box {
  Vec3 lo, hi;
};

class BoxTree {
 public:
  // Item i is boxes[i].
  void Build(const std::vector<Box>& boxes);
  bool empty() const { return nodes_.empty(); }

  // Visits, in a fixed order, every item whose own box, and whose leaf's and its ancestors'
  // boxes, `overlaps(lo, hi)` admits, until `visit(item)` returns true; returns whether one
  // did.
  template <class Overlaps, class Visit>
  bool Any(Overlaps&& overlaps, Visit&& visit) const {
    if (nodes_.empty()) return false;
    uint32_t stack[kMaxDepth];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (!overlaps(node.box.lo, node.box.hi)) continue;
      if (node.count > 0) {
        for (uint32_t i = node.first; i < node.first + node.count; ++i)
          if (overlaps(boxes_[i].lo, boxes_[i].hi) && visit(items_[i])) return true;
        continue;
      }
      const uint32_t left = static_cast<uint32_t>(&node - nodes_.data()) + 1;
      stack[top++] = node.first;  // the right child, after the left one
      stack[top++] = left;
    }
    return false;
  }

 private:
  struct Node {
    Box box;
    uint32_t first = 0;  // a leaf's first item in items_; an inner node's right child
    uint32_t count = 0;  // a leaf's item count; 0 for an inner node (left child follows it)
  };
  static constexpr int kLeafSize = 4;
  // Median splits keep the depth at log2(items / kLeafSize) + 1; the stack holds one node
  // per level plus one.
  static constexpr int kMaxDepth = 72;

  uint32_t BuildNode(const std::vector<Box>& boxes, std::vector<Vec3>& centres, uint32_t begin,
                     uint32_t end);

  std::vector<Node> nodes_;
  std::vector<uint32_t> items_;
  std::vector<Box> boxes_;  // boxes_[i] is item items_[i]'s
};

}  // namespace adaptrace
