// Recursive coordinate bisection of a grid of cells into one region a
// rank, for the domain decomposition (solver/decomposition.cpp). A node
// holding ranks [r0, r1) is cut across the axis along which its particles
// spread over most cells, at the cell boundary that leaves the cost share
// of (r1 - r0) / 2 ranks on the low side, nearest to it; a node of one rank
// is a leaf, that rank's region. Regions are whole cells and tile the grid
// (and everything beyond its ends), so each cell has one owner.
//
// Every cut comes from integer cell coordinates and integer costs (summed
// over the ranks): every rank builds the same tree. One build takes one
// all-reduce a level (the costs of each node's cell layers across each
// axis), ceil(log2 ranks) levels.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "damsph/parallel/ranks.hpp"

namespace damsph {

template <int Dim>
class Bisection {
 public:
  using Cell = std::array<std::int32_t, Dim>;
  // Cells [lo, hi) along each axis: box[0] is lo, box[1] hi.
  using Box = std::array<std::array<std::int64_t, Dim>, 2>;

  // One region: every cell is rank 0's.
  Bisection() = default;

  // The tree for `parts` regions over particles in cells[i] (within the
  // grid's `extent` cells along each axis) with cost cost(i); with `reduce`
  // the particles are this rank's share and the costs are summed over the
  // ranks. `owners` (when given) gets each particle's rank.
  template <class Cost>
  static Bisection build(std::span<const Cell> cells, const Cost& cost, const Cell& extent, int parts,
                         const Ranks* reduce, std::vector<std::int32_t>* owners = nullptr) {
    Bisection b;
    b.nodes_.assign(1, Node{-1, 0, -1, -1, 0, parts});
    std::vector<Box> region{Box{}};  // each node's cells, within the grid
    region[0][1] = {};
    for (int d = 0; d < Dim; ++d) region[0][1][d] = extent[d];
    std::vector<std::int32_t> scratch;
    std::vector<std::int32_t>& node_of = owners ? *owners : scratch;  // each particle's node, a leaf at the end
    node_of.assign(cells.size(), 0);
    std::vector<int> level{0};
    while (!level.empty()) {
      std::vector<int> split;
      for (const int k : level)
        if (b.nodes_[static_cast<std::size_t>(k)].r1 - b.nodes_[static_cast<std::size_t>(k)].r0 > 1) split.push_back(k);
      if (split.empty()) break;
      // The cost of each layer of cells across each axis of each node's
      // region, every axis's after the other: one pass, one all-reduce.
      std::vector<int> slot(b.nodes_.size(), -1);
      std::vector<std::size_t> offset(split.size() * Dim + 1, 0);
      for (std::size_t s = 0; s < split.size(); ++s) {
        slot[static_cast<std::size_t>(split[s])] = static_cast<int>(s);
        const Box& r = region[static_cast<std::size_t>(split[s])];
        for (int d = 0; d < Dim; ++d) {
          const std::size_t a = s * Dim + static_cast<std::size_t>(d);
          offset[a + 1] = offset[a] + static_cast<std::size_t>(std::max<std::int64_t>(0, r[1][d] - r[0][d]));
        }
      }
      std::vector<std::uint64_t> hist(offset.back(), 0);
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const int s = slot[static_cast<std::size_t>(node_of[i])];
        if (s < 0) continue;
        const auto su = static_cast<std::size_t>(s);
        const Box& r = region[static_cast<std::size_t>(node_of[i])];
        const std::uint64_t w = cost(i);
        for (int d = 0; d < Dim; ++d)
          hist[offset[su * Dim + static_cast<std::size_t>(d)] + static_cast<std::size_t>(cells[i][d] - r[0][d])] += w;
      }
      if (reduce) reduce->sum(hist);
      // Each node cut across the axis of the widest spread of its particles
      // (the lowest axis of a tie), at the layer boundary nearest the low
      // side's share.
      std::vector<int> next;
      for (std::size_t s = 0; s < split.size(); ++s) {
        const auto k = static_cast<std::size_t>(split[s]);
        int axis = 0;
        std::size_t first = 0, last = 0, widest = 0;  // the axis's occupied layers [first, last)
        for (int d = 0; d < Dim; ++d) {
          const std::size_t a = s * Dim + static_cast<std::size_t>(d);
          std::size_t f = offset[a], l = offset[a + 1];
          while (f < l && hist[f] == 0) ++f;
          while (l > f && hist[l - 1] == 0) --l;
          if (l - f > widest) {
            widest = l - f;
            axis = d;
            first = f - offset[a];
            last = l - offset[a];
          }
        }
        const int r0 = b.nodes_[k].r0, r1 = b.nodes_[k].r1, rm = r0 + (r1 - r0) / 2;
        const std::span<const std::uint64_t> h(hist.data() + offset[s * Dim + static_cast<std::size_t>(axis)], last);
        std::uint64_t total = 0;
        for (std::size_t j = first; j < last; ++j) total += h[j];
        const auto num = static_cast<std::uint64_t>(rm - r0), den = static_cast<std::uint64_t>(r1 - r0);
        const std::uint64_t target = total * num;  // the low side's share, times den
        std::size_t best = first;
        std::uint64_t prefix = 0, best_gap = std::numeric_limits<std::uint64_t>::max();
        for (std::size_t j = first; j <= last; ++j) {
          const std::uint64_t at = prefix * den, gap = at > target ? at - target : target - at;
          if (gap < best_gap) {
            best_gap = gap;
            best = j;
          }
          if (j < last) prefix += h[j];
        }
        const int a = static_cast<int>(b.nodes_.size());
        const std::int64_t cut = region[k][0][axis] + static_cast<std::int64_t>(best);
        Box low = region[k], high = region[k];
        low[1][axis] = cut;
        high[0][axis] = cut;
        region.push_back(low);
        region.push_back(high);
        b.nodes_.push_back(Node{-1, 0, -1, -1, r0, rm});
        b.nodes_.push_back(Node{-1, 0, -1, -1, rm, r1});
        Node& n = b.nodes_[k];
        n.axis = axis;
        n.cut = cut;
        n.low = a;
        n.high = a + 1;
        next.push_back(a);
        next.push_back(a + 1);
      }
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const Node& n = b.nodes_[static_cast<std::size_t>(node_of[i])];
        if (n.axis >= 0) node_of[i] = cells[i][n.axis] < n.cut ? n.low : n.high;
      }
      level.swap(next);
    }
    for (auto& k : node_of) k = b.nodes_[static_cast<std::size_t>(k)].r0;
    b.boxes();
    return b;
  }

  // Whether every cell within `reach` of c along every axis is rank r's.
  bool inside(const Cell& c, std::int64_t reach, int r) const {
    const auto& box = box_[static_cast<std::size_t>(r)];
    for (int d = 0; d < Dim; ++d)
      if (c[d] - reach < box[0][d] || c[d] + reach >= box[1][d]) return false;
    return true;
  }

  // The rank whose region holds cell c.
  int owner(const Cell& c) const {
    const Node* n = &nodes_[0];
    while (n->axis >= 0) n = &nodes_[static_cast<std::size_t>(c[n->axis] < n->cut ? n->low : n->high)];
    return n->r0;
  }

  // The ranks whose regions hold a cell within `reach` cells of c along
  // every axis (c's own owner among them), in rank order.
  void near(const Cell& c, std::int64_t reach, std::vector<int>& out) const {
    out.clear();
    visit(0, c, reach, out);
  }

  // The cuts, root first, level by level: "x, z, z" (the axis of each).
  std::string cuts() const {
    static constexpr char names[3] = {'x', Dim == 2 ? 'z' : 'y', 'z'};
    std::string s;
    for (const auto& n : nodes_)
      if (n.axis >= 0) {
        if (!s.empty()) s += ", ";
        s += names[n.axis];
      }
    return s.empty() ? "none" : s;
  }

 private:
  struct Node {
    int axis;          // the cut's axis; -1: a leaf
    std::int64_t cut;  // cells below it along the axis are the low side's
    int low, high;     // the children's nodes
    int r0, r1;        // the ranks [r0, r1) of the node; a leaf is rank r0's region
  };
  std::vector<Node> nodes_{Node{-1, 0, -1, -1, 0, 1}};
  // Each rank's region as a box of cells [lo, hi) (unbounded: the int64
  // limits), for inside().
  std::vector<Box> box_{whole()};

  static Box whole() {
    Box b;
    b[0].fill(std::numeric_limits<std::int64_t>::min() / 2);
    b[1].fill(std::numeric_limits<std::int64_t>::max() / 2);
    return b;
  }

  void boxes() {
    box_.assign(static_cast<std::size_t>(nodes_[0].r1), whole());
    std::vector<std::pair<int, Box>> todo{{0, whole()}};
    while (!todo.empty()) {
      auto [k, b] = todo.back();
      todo.pop_back();
      const Node& n = nodes_[static_cast<std::size_t>(k)];
      if (n.axis < 0) {
        box_[static_cast<std::size_t>(n.r0)] = b;
        continue;
      }
      Box low = b, high = b;
      low[1][n.axis] = std::min(low[1][n.axis], n.cut);
      high[0][n.axis] = std::max(high[0][n.axis], n.cut);
      todo.emplace_back(n.low, low);
      todo.emplace_back(n.high, high);
    }
  }

  void visit(int k, const Cell& c, std::int64_t reach, std::vector<int>& out) const {
    const Node& n = nodes_[static_cast<std::size_t>(k)];
    if (n.axis < 0) {
      out.push_back(n.r0);
      return;
    }
    const std::int64_t x = c[n.axis];
    if (x - reach < n.cut) visit(n.low, c, reach, out);
    if (x + reach >= n.cut) visit(n.high, c, reach, out);
  }
};

}  // namespace damsph
