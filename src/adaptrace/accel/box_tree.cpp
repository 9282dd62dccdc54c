#include <adaptrace/accel/box_tree.h>

#include <algorithm>
#include <numeric>

namespace adaptrace {

void BoxTree::Build(const std::vector<Box>& boxes) {
  nodes_.clear();
  boxes_.clear();
  items_.resize(boxes.size());
  std::iota(items_.begin(), items_.end(), 0u);
  if (boxes.empty()) return;
  std::vector<Vec3> centres(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i) centres[i] = (boxes[i].lo + boxes[i].hi) * 0.5f;
  nodes_.reserve(2 * (boxes.size() / kLeafSize + 1));
  BuildNode(boxes, centres, 0, static_cast<uint32_t>(boxes.size()));
  boxes_.resize(items_.size());
  for (size_t i = 0; i < items_.size(); ++i) boxes_[i] = boxes[items_[i]];
}

uint32_t BoxTree::BuildNode(const std::vector<Box>& boxes, std::vector<Vec3>& centres,
                            uint32_t begin, uint32_t end) {
  const uint32_t index = static_cast<uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Box box = boxes[items_[begin]];
  Vec3 centre_lo = centres[items_[begin]], centre_hi = centre_lo;
  for (uint32_t i = begin + 1; i < end; ++i) {
    const uint32_t item = items_[i];
    box.lo = Min(box.lo, boxes[item].lo), box.hi = Max(box.hi, boxes[item].hi);
    centre_lo = Min(centre_lo, centres[item]), centre_hi = Max(centre_hi, centres[item]);
  }
  nodes_[index].box = box;
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  // Split at the median of the centres along their widest axis.
  const Vec3 extent = centre_hi - centre_lo;
  const int axis =
      extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
  const auto key = [&](uint32_t item) {
    const Vec3& c = centres[item];
    return axis == 0 ? c.x : (axis == 1 ? c.y : c.z);
  };
  const uint32_t middle = begin + (end - begin) / 2;
  std::nth_element(
      items_.begin() + begin, items_.begin() + middle, items_.begin() + end,
      [&](uint32_t a, uint32_t b) { return key(a) < key(b) || (key(a) == key(b) && a < b); });
  BuildNode(boxes, centres, begin, middle);  // the left child: index + 1
  const uint32_t right = BuildNode(boxes, centres, middle, end);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

}  // namespace adaptrace
