#include "artisan/modeling/segmentation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <queue>
#include <utility>

#include "artisan/common/error.h"

namespace artisan::modeling {

namespace {

struct QueueEntry {
  double cost;
  int a;
  int b;
  std::uint32_t va;
  std::uint32_t vb;
  bool operator>(const QueueEntry& o) const {
    if (cost != o.cost) return cost > o.cost;
    if (a != o.a) return a > o.a;
    return b > o.b;
  }
};
using MinQueue = std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<>>;

/// (cost, a, b) lexicographic: the order in which the planar queue pops its entries.
bool popsBefore(const QueueEntry& x, const QueueEntry& y) {
  if (x.cost != y.cost) return x.cost < y.cost;
  if (x.a != y.a) return x.a < y.a;
  return x.b < y.b;
}

/// Order-preserving map of a double (not NaN) to an unsigned integer; -0 and +0 compare equal
/// as doubles, so both map to +0.
std::uint64_t orderBits(double x) {
  const auto u = std::bit_cast<std::uint64_t>(x == 0.0 ? 0.0 : x);
  return (u >> 63) != 0 ? ~u : u | (std::uint64_t{1} << 63);
}

/// A radix heap (Ahuja, Mehlhorn, Orlin and Tarjan 1990) over the 128-bit key (cost, a, b),
/// which pops exactly in popsBefore order. It needs every pushed key to be at least the last
/// minimum it found (a monotone queue): the planar merge pushes only entries costlier than the
/// queue's current minimum. The key is read as 32 hexadecimal digits; an entry lives in the
/// bucket (digit position, digit value) of the highest digit in which it differs from that
/// minimum, and buckets in (position, value) order hold ever larger keys. Finding the next
/// minimum redistributes the lowest non-empty bucket into lower positions. Each entry moves a
/// few times, through contiguous memory, instead of sifting through a binary heap of 10^5
/// entries with a cache miss per level. Digits of one bit (129 buckets) moved each entry 8.7
/// times on the benchmark's frame (doubles that agree in their leading bits), hexadecimal
/// digits 4.9 times (the stage about 71 -> 63 ms). Measured no better: 2-bit digits, 8-bit
/// digits (4096 buckets), blocks of 21 entries, and a small binary heap for the lowest bucket.
class RadixHeap {
 public:
  /// Empties the heap; `expected` entries at once are provisioned.
  void clear(std::size_t expected) {
    bucket0_.clear();
    head_.fill(kNil);
    tail_.fill(kNil);
    blocks_.clear();
    blocks_.reserve(expected / kBlockEntries + 2 * kBuckets);
    free_ = kNil;
    nonempty_ = {};
    size_ = 0;
    last_hi_ = 0;
    last_lo_ = 0;
  }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  /// Whether e can be pushed (its key is not below the last minimum found).
  [[nodiscard]] bool admits(const QueueEntry& e) const {
    const std::uint64_t hi = orderBits(e.cost);
    return hi != last_hi_ ? hi > last_hi_ : lo(e) >= last_lo_;
  }
  void push(const QueueEntry& e) {
    put(e);
    ++size_;
  }
  /// The minimum (not empty).
  [[nodiscard]] const QueueEntry& top() {
    settle();
    return bucket0_.back();
  }
  void pop() {
    settle();
    bucket0_.pop_back();
    --size_;
    if (bucket0_.empty()) nonempty_[0] &= ~std::uint64_t{1};
  }

 private:
  /// Bucket 0: the entries equal to the last minimum. Bucket 16 p + v (p = 0..31, v = 1..15):
  /// the entries whose highest hexadecimal digit differing from it is digit p (of the low 64
  /// bits for p < 16, of the cost bits above), of value v (above the minimum's digit there).
  static constexpr int kDigitBits = 4;
  static constexpr int kDigits = 128 / kDigitBits;
  static constexpr int kBuckets = kDigits << kDigitBits;
  static constexpr int kWords = kBuckets / 64;
  static constexpr std::int32_t kNil = -1;
  /// Buckets 1..511 are lists of blocks from one pool: the entries move between buckets at
  /// every settle, and a vector per bucket would leave each bucket with its own megabytes of
  /// capacity (regrown, copied and scattered over the address space).
  static constexpr int kBlockEntries = 42;
  struct Block {
    std::array<QueueEntry, kBlockEntries> entries;
    std::int32_t next;
    std::int32_t count;
  };

  static std::uint64_t lo(const QueueEntry& e) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(e.a)) << 32) |
           static_cast<std::uint32_t>(e.b);
  }
  /// The bucket of a key that differs from the last minimum in the 64-bit half x (from its
  /// value last there), `base` the half's first digit position.
  static int bucketOf(std::uint64_t x, std::uint64_t last, int base) {
    const int digit = (63 - std::countl_zero(x ^ last)) / kDigitBits;
    const auto value = static_cast<int>((x >> (kDigitBits * digit)) & ((1U << kDigitBits) - 1));
    return ((base + digit) << kDigitBits) + value;
  }
  [[nodiscard]] int bucketOf(const QueueEntry& e) const {
    const std::uint64_t hi = orderBits(e.cost);
    if (hi != last_hi_) return bucketOf(hi, last_hi_, kDigits / 2);
    const std::uint64_t l = lo(e);
    return l != last_lo_ ? bucketOf(l, last_lo_, 0) : 0;
  }
  std::int32_t newBlock() {
    std::int32_t b = free_;
    if (b != kNil) {
      free_ = blocks_[static_cast<std::size_t>(b)].next;
    } else {
      b = static_cast<std::int32_t>(blocks_.size());
      blocks_.emplace_back();
    }
    Block& block = blocks_[static_cast<std::size_t>(b)];
    block.next = kNil;
    block.count = 0;
    return b;
  }
  // By value: settle() passes entries of blocks_, which newBlock() may reallocate.
  void put(const QueueEntry e) {
    const int k = bucketOf(e);
    nonempty_[static_cast<std::size_t>(k >> 6)] |= std::uint64_t{1} << (k & 63);
    if (k == 0) {
      bucket0_.push_back(e);
      return;
    }
    const auto bucket = static_cast<std::size_t>(k);
    std::int32_t t = tail_[bucket];
    if (t == kNil) {
      min_[bucket] = e;
    } else if (popsBefore(e, min_[bucket])) {
      min_[bucket] = e;
    }
    if (t == kNil || blocks_[static_cast<std::size_t>(t)].count == kBlockEntries) {
      const std::int32_t b = newBlock();
      if (t == kNil) {
        head_[bucket] = b;
      } else {
        blocks_[static_cast<std::size_t>(t)].next = b;
      }
      tail_[bucket] = b;
      t = b;
    }
    Block& block = blocks_[static_cast<std::size_t>(t)];
    block.entries[static_cast<std::size_t>(block.count++)] = e;
  }
  /// Makes bucket 0 hold the minimum.
  void settle() {
    if ((nonempty_[0] & 1U) != 0) return;
    int k = 0;
    for (std::size_t word = 0; word < kWords; ++word) {
      if (nonempty_[word] != 0) {
        k = static_cast<int>(64 * word) + std::countr_zero(nonempty_[word]);
        break;
      }
    }
    const auto bucket = static_cast<std::size_t>(k);
    nonempty_[bucket >> 6] &= ~(std::uint64_t{1} << (k & 63));
    const std::int32_t first = head_[bucket];
    head_[bucket] = kNil;
    tail_[bucket] = kNil;
    const QueueEntry& best = min_[bucket];
    last_hi_ = orderBits(best.cost);
    last_lo_ = lo(best);
    // Every entry goes to a lower bucket; a block is freed once read (put may reuse it then).
    for (std::int32_t b = first; b != kNil;) {
      if (const std::int32_t next = blocks_[static_cast<std::size_t>(b)].next; next != kNil) {
        const auto* bytes = reinterpret_cast<const char*>(&blocks_[static_cast<std::size_t>(next)]);
        for (std::size_t line = 0; line < sizeof(Block); line += 64)
          __builtin_prefetch(bytes + line);
      }
      const std::int32_t count = blocks_[static_cast<std::size_t>(b)].count;
      for (std::int32_t i = 0; i < count; ++i) {
        put(blocks_[static_cast<std::size_t>(b)].entries[static_cast<std::size_t>(i)]);
      }
      const std::int32_t next = blocks_[static_cast<std::size_t>(b)].next;
      blocks_[static_cast<std::size_t>(b)].next = free_;
      free_ = b;
      b = next;
    }
  }

  std::vector<QueueEntry> bucket0_;  ///< entries equal to the last minimum (usually one)
  std::vector<Block> blocks_;
  std::array<std::int32_t, kBuckets> head_{};
  std::array<std::int32_t, kBuckets> tail_{};
  std::array<QueueEntry, kBuckets> min_{};  ///< each bucket's first minimal entry
  std::int32_t free_ = kNil;
  std::array<std::uint64_t, kWords> nonempty_{};
  std::size_t size_ = 0;
  std::uint64_t last_hi_ = 0;
  std::uint64_t last_lo_ = 0;
};

/// The version pair of the newest re-evaluation of each region pair (open addressing, linear
/// probing, key and value in one 16-byte slot). The planar queue starts with one entry per
/// mesh edge, so two regions sharing a boundary of k edges hold k entries; without this record
/// each of them would be re-evaluated and re-pushed when popped stale (the former 926k pops /
/// 670k re-pushes for 65.5k merges on 256 x 256). With it, a stale entry is dropped when an
/// entry of the same pair at the current versions is already queued. A record whose regions
/// have merged or changed since is dead for good (versions only grow) and its slot is reused.
class PairStamps {
 public:
  void reset(std::size_t expected) {
    std::size_t cap = 16;
    while (cap < 2 * expected) cap *= 2;
    slots_.assign(cap, Slot{kEmpty, 0});
    used_ = 0;
  }
  /// 0 when key maps to value, 1 when it mapped to another value (now to value), -1 when absent.
  int find(std::uint64_t key, std::uint64_t value) {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t slot = hash(key) & mask;; slot = (slot + 1) & mask) {
      Slot& s = slots_[slot];
      if (s.key == kEmpty) return -1;
      if (s.key == key) {
        if (s.value == value) return 0;
        s.value = value;
        return 1;
      }
    }
  }
  /// Records (key -> value); returns false when key already maps to value. `live(key, value)`
  /// tells whether a record can still match (its slot is reused otherwise).
  template <typename Live>
  bool update(std::uint64_t key, std::uint64_t value, const Live& live) {
    const std::size_t mask = slots_.size() - 1;
    std::size_t slot = hash(key) & mask;
    std::size_t reuse = kNone;
    for (;; slot = (slot + 1) & mask) {
      Slot& s = slots_[slot];
      if (s.key == key) {
        if (s.value == value) return false;
        s.value = value;
        return true;
      }
      if (s.key == kEmpty) break;
      if (reuse == kNone && !live(s.key, s.value)) reuse = slot;
    }
    if (reuse != kNone) {
      slots_[reuse] = Slot{key, value};
      return true;
    }
    slots_[slot] = Slot{key, value};
    if (4 * ++used_ > 3 * slots_.size()) rehash(live);
    return true;
  }

 private:
  struct Slot {
    std::uint64_t key;
    std::uint64_t value;
  };
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static constexpr std::size_t kNone = ~std::size_t{0};
  static std::size_t hash(std::uint64_t key) {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> 24);
  }
  template <typename Live>
  void rehash(const Live& live) {
    auto old = std::move(slots_);
    std::size_t kept = 0;
    for (const Slot& s : old) kept += s.key != kEmpty && live(s.key, s.value);
    std::size_t cap = 16;
    while (cap < 2 * kept + 16) cap *= 2;
    slots_.assign(std::max(cap, old.size()), Slot{kEmpty, 0});
    const std::size_t mask = slots_.size() - 1;
    used_ = 0;
    for (const Slot& s : old) {
      if (s.key == kEmpty || !live(s.key, s.value)) continue;
      std::size_t slot = hash(s.key) & mask;
      while (slots_[slot].key != kEmpty) slot = (slot + 1) & mask;
      slots_[slot] = s;
      ++used_;
    }
  }
  std::vector<Slot> slots_;
  std::size_t used_ = 0;
};

std::uint64_t pairKey(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(a, b))) << 32) |
         static_cast<std::uint32_t>(std::max(a, b));
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

/// A region's union-find parent and version (merges so far, as root or dropped), side by side:
/// the queue's pops read both of two random regions.
struct RegionNode {
  int parent;
  std::uint32_t version;
};

template <typename Nodes>
int findRoot(Nodes& nodes, int i) {
  while (nodes[i].parent != i) {
    nodes[i].parent = nodes[nodes[i].parent].parent;
    i = nodes[i].parent;
  }
  return i;
}

/// A region while merging, in two cache lines: plane moments (weight, sum, upper triangle of
/// the second moments, relative to a reference point), their fit error, and the first few
/// records of the region's pair re-evaluations (see `reevaluated` in segmentPlanes).
struct alignas(64) MergeRegion {
  static constexpr int kPairSlots = 4;
  double w;
  double sx, sy, sz;
  double xx, xy, xz, yy, yz, zz;
  double error;
  std::array<int, kPairSlots> pair_partner;
  std::array<std::uint32_t, kPairSlots> pair_version;
  std::uint32_t pairs_overflowed;

  void add(const Eigen::Vector3d& p, double weight) {
    w += weight;
    const double wx = weight * p.x();
    const double wy = weight * p.y();
    const double wz = weight * p.z();
    sx += wx;
    sy += wy;
    sz += wz;
    xx += wx * p.x();
    xy += wx * p.y();
    xz += wx * p.z();
    yy += wy * p.y();
    yz += wy * p.z();
    zz += wz * p.z();
  }
  void absorb(const MergeRegion& o) {
    w += o.w;
    sx += o.sx;
    sy += o.sy;
    sz += o.sz;
    xx += o.xx;
    xy += o.xy;
    xz += o.xz;
    yy += o.yy;
    yz += o.yz;
    zz += o.zz;
  }
};

/// PlaneMoments::fitError of the moments a + b (b may be all zero).
double unionFitError(const MergeRegion& a, const MergeRegion& b) {
  const double w = a.w + b.w;
  if (w < 3.0) return 0.0;
  const double sx = a.sx + b.sx;
  const double sy = a.sy + b.sy;
  const double sz = a.sz + b.sz;
  const double c00 = (a.xx + b.xx) - sx * sx / w;
  const double c01 = (a.xy + b.xy) - sx * sy / w;
  const double c02 = (a.xz + b.xz) - sx * sz / w;
  const double c11 = (a.yy + b.yy) - sy * sy / w;
  const double c12 = (a.yz + b.yz) - sy * sz / w;
  const double c22 = (a.zz + b.zz) - sz * sz / w;
  return std::max(0.0, smallestEigenvalueSymmetric3(c00, c01, c02, c11, c12, c22));
}

/// Scratch memory of segmentPlanes, kept between calls on one thread: a frame's vectors are
/// megabytes, and fresh pages cost about a tenth of the stage.
struct PlanarWorkspace {
  std::vector<MergeRegion> regions;
  std::vector<RegionNode> nodes;
  std::vector<QueueEntry> initial;
  RadixHeap heap;
  /// Re-evaluated entries below the radix heap's last minimum (cheaper than an initial entry
  /// still queued but not than the heap's minimum): rare, a plain heap.
  MinQueue low;
  PairStamps stamps;
  std::vector<int> compact;
  std::vector<Eigen::Vector3d> local;  ///< vertex minus the reference point
  std::vector<double> vertex_weight;   ///< GridMesh::weight
  /// Range-dependent waviness (GridMesh::waviness_px): per region, the sum of its points'
  /// weight times their excess, in sigma_m^2 (the weight-1 excess of the whole region).
  std::vector<double> excess;
};

/// The sigma a flat patch's plane RMS is judged by: the vertices' noise and the surfaces'
/// correlated error.
double flatSigma(const GridMesh& mesh) {
  return mesh.waviness_rms_m2 > 0.0
             ? std::sqrt(mesh.vertex_sigma_m * mesh.vertex_sigma_m + mesh.waviness_rms_m2)
             : mesh.vertex_sigma_m;
}

/// Whether the plane through the union of `patches` has an RMS within `max_rms_m`.
bool isFlatUnion(const PlanarSegmentation& planar, const std::vector<int>& patches,
                 double max_rms_m) {
  PlaneMoments sum;
  for (int k : patches) sum += planar.regions[k].moments;
  return sum.w > 0 && std::sqrt(sum.fitError() / sum.w) <= max_rms_m;
}

}  // namespace

PlanarSegmentation segmentPlanes(const GridMesh& mesh, const PlanarSegmentationParams& params) {
  ARTISAN_THROW_UNLESS(params.merge_threshold_sigma2 > 0.0,
                       "planar segmentation: merge_threshold_sigma2 must be > 0, got ",
                       params.merge_threshold_sigma2);
  const std::size_t n = mesh.size();
  const int w = mesh.width;
  const double threshold =
      params.merge_threshold_sigma2 * std::max(mesh.sigma_m * mesh.sigma_m, 1e-12);

  // Reference point for numerical conditioning of the moments.
  Eigen::Vector3d ref = Eigen::Vector3d::Zero();
  std::size_t nv = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (mesh.vertex(i)) {
      ref += mesh.p_FP[i];
      ++nv;
    }
  }
  if (nv > 0) ref /= static_cast<double>(nv);

  thread_local PlanarWorkspace ws;
  auto& regions = ws.regions;
  auto& nodes = ws.nodes;
  MergeRegion blank{};
  blank.pair_partner.fill(-1);
  regions.assign(n, blank);
  nodes.resize(n);
  for (std::size_t i = 0; i < n; ++i) nodes[i] = {static_cast<int>(i), 0};
  // Each vertex enters 1 + degree regions: its point and weight once.
  std::vector<Eigen::Vector3d>& local = ws.local;
  std::vector<double>& vertex_weight = ws.vertex_weight;
  local.resize(n);
  vertex_weight.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!mesh.vertex(i)) continue;
    local[i] = mesh.p_FP[i] - ref;
    vertex_weight[i] = mesh.weight(i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!mesh.vertex(i)) continue;
    const int r = static_cast<int>(i) / w;
    const int c = static_cast<int>(i) % w;
    const int degree = std::popcount(mesh.links[i]);
    const double weight = 1.0 / (1.0 + degree);
    MergeRegion& m = regions[i];
    m.add(local[i], weight * vertex_weight[i]);
    for (int k = 0; k < 8; ++k) {
      if (mesh.linked(i, k)) {
        const std::size_t j = mesh.index(r + kMeshDr[k], c + kMeshDc[k]);
        m.add(local[j], weight * vertex_weight[j]);
      }
    }
    m.error = unionFitError(m, MergeRegion{});
  }
  // Correlated error (GridMesh::waviness_m2): two patches of one plane raise E by about
  // (sigma^2 + n_small v) chi^2_3, so E_T is compared with the threshold in those units (the
  // queue orders by the scaled cost; v = 0 leaves it E_T). With a per-vertex v
  // (GridMesh::waviness_px), n_small v is the smaller patch's sum of weight times v.
  const double sigma2 = std::max(mesh.sigma_m * mesh.sigma_m, 1e-12);
  const double wavy = mesh.waviness_m2 / sigma2;
  const bool wavy_px = wavy > 0.0 && mesh.waviness_px.size() == n;
  std::vector<double>& excess = ws.excess;
  excess.clear();
  if (wavy_px) {
    excess.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      if (!mesh.vertex(i)) continue;
      const int r = static_cast<int>(i) / w;
      const int c = static_cast<int>(i) % w;
      const double weight = 1.0 / (1.0 + std::popcount(mesh.links[i]));
      double sum = vertex_weight[i] * mesh.wavinessAt(i);
      for (int k = 0; k < 8; ++k) {
        if (mesh.linked(i, k)) {
          const std::size_t j = mesh.index(r + kMeshDr[k], c + kMeshDc[k]);
          sum += vertex_weight[j] * mesh.wavinessAt(j);
        }
      }
      excess[i] = weight * sum / sigma2;
    }
  }
  // The union's fit error of the last cost evaluated: a merge right after its re-evaluation
  // takes it as the merged region's error (the same sums in the same order, so the same bits).
  double last_union_error = 0.0;
  const auto cost = [&](int a, int b) {
    last_union_error = unionFitError(regions[a], regions[b]);
    const double e = last_union_error - regions[a].error - regions[b].error;
    if (wavy_px) {
      const int small = regions[a].w <= regions[b].w ? a : b;
      return e / (1.0 + excess[static_cast<std::size_t>(small)]);
    }
    return wavy > 0.0 ? e / (1.0 + wavy * std::min(regions[a].w, regions[b].w)) : e;
  };

  // One entry per mesh edge, all at versions 0: a sorted stream, merged on the fly with the
  // heap of re-evaluated entries (the same pop order as one queue holding both).
  auto& initial = ws.initial;
  initial.clear();
  initial.reserve(mesh.edgeCount());
  // Forward neighbours in increasing index: (0, +1), (+1, -1), (+1, 0), (+1, +1).
  constexpr int kForward[4] = {0, 3, 2, 1};
  for (std::size_t i = 0; i < n; ++i) {
    if (!mesh.vertex(i)) continue;
    const int r = static_cast<int>(i) / w;
    const int c = static_cast<int>(i) % w;
    for (const int k : kForward) {
      if (!mesh.linked(i, k)) continue;
      const int j = static_cast<int>(mesh.index(r + kMeshDr[k], c + kMeshDc[k]));
      const int a = static_cast<int>(i);
      initial.push_back({cost(a, j), a, j, 0, 0});
    }
  }
  if (!std::is_sorted(initial.begin(), initial.end(), popsBefore)) {
    std::sort(initial.begin(), initial.end(), popsBefore);
  }
  std::size_t next_initial = 0;
  RadixHeap& heap = ws.heap;
  heap.clear(initial.size());
  MinQueue& low = ws.low;
  low = MinQueue{};
  // The queue is the union of three: the initial entries not yet popped, the radix heap and
  // `low`. The smallest of their heads is the queue's minimum.
  enum class Source { kNone, kInitial, kHeap, kLow };
  const auto minimum = [&] {
    Source source = Source::kNone;
    const QueueEntry* best = nullptr;
    const auto consider = [&](const QueueEntry& e, Source s) {
      if (best == nullptr || popsBefore(e, *best)) {
        best = &e;
        source = s;
      }
    };
    if (next_initial < initial.size()) consider(initial[next_initial], Source::kInitial);
    if (!heap.empty()) consider(heap.top(), Source::kHeap);
    if (!low.empty()) consider(low.top(), Source::kLow);
    return std::pair{source, best};
  };
  const auto pop = [&](Source source) {
    QueueEntry e;
    if (source == Source::kInitial) {
      e = initial[next_initial++];
    } else if (source == Source::kHeap) {
      e = heap.top();
      heap.pop();
    } else {
      e = low.top();
      low.pop();
    }
    return e;
  };
  const auto push = [&](const QueueEntry& e) {
    if (heap.admits(e)) {
      heap.push(e);
    } else {
      low.push(e);
    }
  };

  PlanarSegmentation out;
  PairStamps& stamps = ws.stamps;
  stamps.reset(initial.size() / 16);
  // A record (lo, hi) -> (version lo, version hi) can match again only while both are at those
  // versions (a merge bumps the version of both regions).
  const auto live = [&](std::uint64_t key, std::uint64_t value) {
    return nodes[key >> 32].version == static_cast<std::uint32_t>(value >> 32) &&
           nodes[key & 0xFFFFFFFFU].version == static_cast<std::uint32_t>(value);
  };
  // Records that the pair of roots (ra, rb) is re-evaluated at their current versions; false
  // when it already was (an entry of the pair at these versions is queued). The record lives
  // with the pair's owner, the region of the lower version (then the lower index), whose
  // records all die when it merges: it has few partners and the check touches memory the
  // re-evaluation reads anyway. An owner with more live records than its slots keeps the rest
  // in `stamps`, keyed by the pair, valued by both versions.
  const auto reevaluated = [&](int ra, int rb) {
    const bool a_owns =
        nodes[ra].version != nodes[rb].version ? nodes[ra].version < nodes[rb].version : ra < rb;
    const int owner = a_owns ? ra : rb;
    const int partner = a_owns ? rb : ra;
    const std::uint32_t vp = nodes[partner].version;
    MergeRegion& o = regions[owner];
    for (int k = 0; k < MergeRegion::kPairSlots; ++k) {
      if (o.pair_partner[k] == partner) {
        if (o.pair_version[k] == vp) return false;
        o.pair_version[k] = vp;
        return true;
      }
    }
    const std::uint64_t stamp =
        ra < rb ? (static_cast<std::uint64_t>(nodes[ra].version) << 32) | nodes[rb].version
                : (static_cast<std::uint64_t>(nodes[rb].version) << 32) | nodes[ra].version;
    if (o.pairs_overflowed != 0) {
      // Already in the table (then it stays there)?
      const int found = stamps.find(pairKey(ra, rb), stamp);
      if (found >= 0) return found == 1;
    }
    // The first slot that is empty or whose record is dead (its partner has changed since):
    // looked for only now, as it reads the partners' nodes.
    int free_slot = -1;
    for (int k = 0; k < MergeRegion::kPairSlots && free_slot < 0; ++k) {
      const int q = o.pair_partner[k];
      if (q < 0 || nodes[q].version != o.pair_version[k]) free_slot = k;
    }
    if (free_slot >= 0) {
      o.pair_partner[free_slot] = partner;
      o.pair_version[free_slot] = vp;
      return true;
    }
    o.pairs_overflowed = 1;
    return stamps.update(pairKey(ra, rb), stamp, live);
  };
  // The root of i without shortening paths (for prefetching).
  const auto peekRoot = [&](int i) {
    while (nodes[i].parent != i) i = nodes[i].parent;
    return i;
  };
  for (;;) {
    const Source source = minimum().first;
    if (source == Source::kNone) break;
    QueueEntry top = pop(source);
    // The entry after this one is the queue's minimum now (handling this one pushes nothing
    // cheaper): fetch its regions' records while this one is handled. Its roots may change
    // (this entry may merge them): then the fetch is merely wasted. A re-evaluated entry names
    // the roots it was evaluated at, most often roots still: their nodes and records are
    // fetched without waiting for the nodes; an initial entry names vertices, whose roots are
    // looked up (their nodes are near the current entry's).
    if (const auto [next_source, next] = minimum(); next != nullptr) {
      const bool names_roots = next_source != Source::kInitial;
      for (const int v : {next->a, next->b}) {
        const int r = names_roots ? v : peekRoot(v);
        const auto* line = reinterpret_cast<const char*>(&regions[static_cast<std::size_t>(r)]);
        if (names_roots) __builtin_prefetch(&nodes[static_cast<std::size_t>(r)]);
        __builtin_prefetch(line);
        __builtin_prefetch(line + 64);
      }
    }
    const int ra = findRoot(nodes, top.a);
    const int rb = findRoot(nodes, top.b);
    if (ra == rb) continue;
    // Both regions are read below (records, moments): fetch their lines together.
    for (const int r : {ra, rb}) {
      const auto* line = reinterpret_cast<const char*>(&regions[static_cast<std::size_t>(r)]);
      __builtin_prefetch(line);
      __builtin_prefetch(line + 64);
    }
    bool reevaluated_now = false;
    if (ra != top.a || rb != top.b || nodes[ra].version != top.va || nodes[rb].version != top.vb) {
      // Stale. An entry of this pair at the current versions already queued: drop this one.
      if (!reevaluated(ra, rb)) continue;
      const std::uint32_t va = nodes[ra].version;
      const std::uint32_t vb = nodes[rb].version;
      // Re-evaluate. Still the cheapest? Then it is current and merges now.
      top = {cost(ra, rb), ra, rb, va, vb};
      reevaluated_now = true;
      const QueueEntry* next = minimum().second;
      if (next != nullptr && top.cost > next->cost) {
        push(top);
        continue;
      }
    }
    if (top.cost > threshold) break;
    const int keep = regions[ra].w >= regions[rb].w ? ra : rb;
    const int drop = keep == ra ? rb : ra;
    regions[keep].absorb(regions[drop]);
    if (wavy_px) excess[static_cast<std::size_t>(keep)] += excess[static_cast<std::size_t>(drop)];
    regions[keep].error =
        reevaluated_now ? last_union_error : unionFitError(regions[keep], MergeRegion{});
    regions[keep].pair_partner.fill(-1);
    regions[keep].pairs_overflowed = 0;
    ++nodes[keep].version;
    ++nodes[drop].version;  // never a root again: its records die too
    nodes[drop].parent = keep;
    ++out.merges;
  }

  out.labels.assign(n, -1);
  std::vector<int>& compact = ws.compact;
  compact.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (!mesh.vertex(i)) continue;
    const int root = findRoot(nodes, static_cast<int>(i));
    if (compact[root] < 0) {
      compact[root] = static_cast<int>(out.regions.size());
      out.regions.emplace_back();
    }
    const int label = compact[root];
    out.labels[i] = label;
    out.regions[label].moments.add(mesh.p_FP[i], vertex_weight[i]);
    ++out.regions[label].count;
  }
  for (PlanarRegion& region : out.regions) {
    // Refit about the centroid for precision.
    PlaneMoments centred;
    centred.w = region.moments.w;
    centred.ss = region.moments.scatter();
    region.plane = centred.fit();
    const Eigen::Vector3d mean = region.moments.s / region.moments.w;
    if (region.plane.normal_F.dot(mesh.p_FS - mean) < 0) region.plane.normal_F *= -1.0;
    region.plane.offset_m = region.plane.normal_F.dot(mean);
    region.rms_m = std::sqrt(region.plane.sum_sq_m2 / region.moments.w);
  }
  return out;
}

Eigen::Vector3d oneSidedNormal(const GridMesh& mesh, const std::vector<int>& labels, std::size_t i,
                               int radius) {
  const int w = mesh.width;
  const int h = mesh.height;
  const int r0 = static_cast<int>(i) / w;
  const int c0 = static_cast<int>(i) % w;
  const int label = labels[i];
  PlaneMoments m;
  for (int dr = -radius; dr <= radius; ++dr) {
    for (int dc = -radius; dc <= radius; ++dc) {
      const int r = r0 + dr;
      const int c = c0 + dc;
      if (r < 0 || r >= h || c < 0 || c >= w) continue;
      const std::size_t j = mesh.index(r, c);
      if (labels[j] != label) continue;
      m.add(mesh.p_FP[j] - mesh.p_FP[i]);
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (m.w < 4) return {nan, nan, nan};
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(m.scatter());
  if (eig.eigenvalues()(1) <= 1e-9 * eig.eigenvalues()(2)) return {nan, nan, nan};
  return eig.eigenvectors().col(0).normalized();
}

namespace {

struct Boundary {
  std::size_t edges = 0;
  /// Edges whose continuity is tested: not those next to a patch one pixel wide.
  std::size_t voted = 0;
  std::size_t continuous = 0;
  Boundary& operator+=(const Boundary& o) {
    edges += o.edges;
    voted += o.voted;
    continuous += o.continuous;
    return *this;
  }
};

}  // namespace

QuadricSegmentation segmentQuadrics(const GridMesh& mesh, const PlanarSegmentation& planar,
                                    const QuadricSegmentationParams& params) {
  ARTISAN_THROW_UNLESS(params.flat_rms_sigma > 0.0,
                       "quadric segmentation: flat_rms_sigma must be > 0, got ",
                       params.flat_rms_sigma);
  ARTISAN_THROW_UNLESS(params.min_patch_points >= 9,
                       "quadric segmentation: min_patch_points must be >= 9, got ",
                       params.min_patch_points);
  ARTISAN_THROW_UNLESS(params.merge_threshold_sigma2 > 0.0,
                       "quadric segmentation: merge_threshold_sigma2 must be > 0, got ",
                       params.merge_threshold_sigma2);
  ARTISAN_THROW_UNLESS(params.waviness_threshold_sigma2 > 0.0,
                       "quadric segmentation: waviness_threshold_sigma2 must be > 0, got ",
                       params.waviness_threshold_sigma2);
  ARTISAN_THROW_UNLESS(params.max_boundary_normal_angle_rad > 0.0 &&
                           params.max_boundary_normal_angle_rad <= 1.5707963267948966,
                       "quadric segmentation: max_boundary_normal_angle_rad must be in (0, pi/2], "
                       "got ",
                       params.max_boundary_normal_angle_rad);
  ARTISAN_THROW_UNLESS(params.normal_window_px >= 1 && params.normal_window_px <= 4,
                       "quadric segmentation: normal_window_px must be in [1, 4], got ",
                       params.normal_window_px);
  ARTISAN_THROW_UNLESS(params.min_boundary_edges >= 1,
                       "quadric segmentation: min_boundary_edges must be >= 1");
  ARTISAN_THROW_UNLESS(planar.labels.size() == mesh.size(),
                       "quadric segmentation: planar labels do not match the mesh");
  const std::size_t n = mesh.size();
  const int w = mesh.width;
  const int np = static_cast<int>(planar.regions.size());
  const double sigma2 = std::max(mesh.sigma_m * mesh.sigma_m, 1e-12);
  const double wavy =
      mesh.waviness_m2 / sigma2 * params.waviness_threshold_sigma2 / params.merge_threshold_sigma2;
  const double flat_sigma_m = flatSigma(mesh);

  // Shared moment frame: centroid and RMS extent of all vertices.
  const MomentFrame frame = centredFrame([&](const auto& f) {
    for (std::size_t i = 0; i < n; ++i) {
      if (mesh.vertex(i)) f(mesh.p_FP[i]);
    }
  });

  std::vector<QuadricMoments> qm(static_cast<std::size_t>(np));
  // The image's v (GridMesh::waviness_m2) even where the mesh has a per-vertex one
  // (waviness_px, which segmentPlanes uses): a larger allowance here joins curved patches into
  // quadrics. Measured: the far band's v here too turns a patch of the Kinect floor sequence at
  // 1.24 m into a false cylinder (r 8.5 cm), while the stereo wall needs it only in the planar
  // stage (its planes come out whole and take the ripples in).
  for (std::size_t i = 0; i < n; ++i) {
    const int label = planar.labels[i];
    if (label < 0 || planar.regions[label].count < params.min_patch_points) continue;
    qm[label].add(frame.toLocal(mesh.p_FP[i]), mesh.weight(i));
  }
  std::vector<bool> in_graph(static_cast<std::size_t>(np), false);
  std::vector<bool> flat(static_cast<std::size_t>(np), false);
  std::vector<double> error(static_cast<std::size_t>(np), 0.0);
  for (int k = 0; k < np; ++k) {
    const PlanarRegion& region = planar.regions[k];
    if (region.count < params.min_patch_points) continue;
    // A single patch's error is its plane fit error: a Taubin quadric fitted to a (nearly)
    // flat noisy patch degenerates into a pair of parallel planes hugging the noise band and
    // reports about half the true error, which would inflate every E_T.
    error[k] = params.normalization == QuadricNormalization::kTaubin
                   ? region.plane.sum_sq_m2
                   : qm[k].fitError(frame, params.normalization);
    flat[k] = region.rms_m <= params.flat_rms_sigma * flat_sigma_m;
    in_graph[k] = true;
  }

  // Boundaries between graph patches, with the normal continuity test per edge.
  std::map<std::pair<int, int>, Boundary> boundaries;
  std::vector<Eigen::Vector3d> normal_cache(n, Eigen::Vector3d::Constant(2.0));
  const auto normalAt = [&](std::size_t i) {
    if (normal_cache[i].x() > 1.5) {
      normal_cache[i] = oneSidedNormal(mesh, planar.labels, i, params.normal_window_px);
    }
    return normal_cache[i];
  };
  const double cos_max = std::cos(params.max_boundary_normal_angle_rad);
  // Patches one pixel wide (all in one image row or column: the facets of a pipe a few pixels
  // across at low noise, each row a straight line that any plane through it fits) have no
  // normal of their own: their edges do not vote in the continuity test, and E_T decides.
  std::vector<std::array<int, 4>> span(
      static_cast<std::size_t>(np),
      {std::numeric_limits<int>::max(), -1, std::numeric_limits<int>::max(), -1});
  for (std::size_t i = 0; i < n; ++i) {
    const int l = planar.labels[i];
    if (l < 0) continue;
    const int r = static_cast<int>(i) / w, c = static_cast<int>(i) % w;
    auto& sp = span[l];
    sp[0] = std::min(sp[0], r);
    sp[1] = std::max(sp[1], r);
    sp[2] = std::min(sp[2], c);
    sp[3] = std::max(sp[3], c);
  }
  const auto linePatch = [&](int l) {
    return span[l][0] == span[l][1] || span[l][2] == span[l][3];
  };
  for (std::size_t i = 0; i < n; ++i) {
    const int li = planar.labels[i];
    if (li < 0 || !in_graph[li]) continue;
    const int r = static_cast<int>(i) / w;
    const int c = static_cast<int>(i) % w;
    for (int k = 0; k < 4; ++k) {
      if (!mesh.linked(i, k)) continue;
      const std::size_t j = mesh.index(r + kMeshDr[k], c + kMeshDc[k]);
      const int lj = planar.labels[j];
      if (lj == li || lj < 0 || !in_graph[lj]) continue;
      Boundary& b = boundaries[{std::min(li, lj), std::max(li, lj)}];
      ++b.edges;
      if (linePatch(li) || linePatch(lj)) continue;
      ++b.voted;
      const Eigen::Vector3d ni = normalAt(i);
      const Eigen::Vector3d nj = normalAt(j);
      if (ni.allFinite() && nj.allFinite() && std::abs(ni.dot(nj)) >= cos_max) ++b.continuous;
    }
  }

  // Graph over patches; adjacency maps are small (tens of neighbours), updated eagerly.
  std::vector<std::map<int, Boundary>> adjacency(static_cast<std::size_t>(np));
  for (const auto& [key, b] : boundaries) {
    adjacency[key.first][key.second] = b;
    adjacency[key.second][key.first] = b;
  }
  std::vector<std::uint32_t> version(static_cast<std::size_t>(np), 0);
  std::vector<int> parent(static_cast<std::size_t>(np));
  std::iota(parent.begin(), parent.end(), 0);
  QuadricSegmentation out;
  const auto admissible = [&](const Boundary& b) {
    return b.edges >= params.min_boundary_edges && 2 * b.continuous >= b.voted;
  };
  MinQueue queue;
  const auto pushLink = [&](int a, int b, const Boundary& boundary) {
    if (!admissible(boundary)) {
      ++out.links_rejected_by_boundary;
      return;
    }
    // Far points of a range-dependent sensor weigh less than 1: a union whose weight is below
    // a quadric's 9 parameters has no defined fit error.
    if (qm[a].n + qm[b].n < 9.0) return;
    const double e = (qm[a] + qm[b]).fitError(frame, params.normalization) - error[a] - error[b];
    // Correlated error raises E_T with the patches' size, as in segmentPlanes: allowed
    // merge_threshold_sigma2 sigma^2 + waviness_threshold_sigma2 n_small v.
    queue.push({wavy > 0.0 ? e / (1.0 + wavy * std::min(qm[a].n, qm[b].n)) : e, a, b, version[a],
                version[b]});
  };
  for (const auto& [key, b] : boundaries) pushLink(key.first, key.second, b);
  const double threshold = params.merge_threshold_sigma2 * sigma2;
  while (!queue.empty()) {
    const QueueEntry top = queue.top();
    queue.pop();
    if (parent[top.a] != top.a || parent[top.b] != top.b) continue;
    if (version[top.a] != top.va || version[top.b] != top.vb) continue;
    if (top.cost > threshold) break;
    const int keep = qm[top.a].n >= qm[top.b].n ? top.a : top.b;
    const int drop = keep == top.a ? top.b : top.a;
    qm[keep] += qm[drop];
    error[keep] = qm[keep].fitError(frame, params.normalization);
    ++version[keep];
    parent[drop] = keep;
    ++out.merges;
    out.history.push_back({keep, drop, top.cost});
    adjacency[keep].erase(drop);
    for (const auto& [other, b] : adjacency[drop]) {
      if (other == keep) continue;
      adjacency[keep][other] += b;
      adjacency[other].erase(drop);
      adjacency[other][keep] = adjacency[keep][other];
    }
    adjacency[drop].clear();
    for (const auto& [other, b] : adjacency[keep]) pushLink(keep, other, b);
  }

  out.region_of_planar.assign(static_cast<std::size_t>(np), -1);
  std::vector<int> compact(static_cast<std::size_t>(np), -1);
  for (int k = 0; k < np; ++k) {
    const int root = findRoot(parent, k);
    if (compact[root] < 0) {
      compact[root] = static_cast<int>(out.regions.size());
      out.regions.emplace_back();
      out.regions.back().flat = true;
    }
    QuadricRegion& region = out.regions[compact[root]];
    region.planar_regions.push_back(k);
    region.flat = region.flat && (flat[k] || !in_graph[k]);
    region.count += planar.regions[k].count;
    out.region_of_planar[k] = compact[root];
  }
  // A region is flat when all its patches are and so is their union (merged coplanar pieces
  // of one plane); anything else is a curved-surface candidate.
  for (QuadricRegion& region : out.regions) {
    if (!region.flat || region.planar_regions.size() < 2) continue;
    region.flat = isFlatUnion(planar, region.planar_regions, params.flat_rms_sigma * flat_sigma_m);
  }
  out.labels.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (planar.labels[i] >= 0) out.labels[i] = out.region_of_planar[planar.labels[i]];
  }
  return out;
}

bool isFlatPatchSet(const GridMesh& mesh, const PlanarSegmentation& planar,
                    const std::vector<int>& patches, const QuadricSegmentationParams& params) {
  const double max_rms_m = params.flat_rms_sigma * flatSigma(mesh);
  for (int k : patches) {
    ARTISAN_THROW_UNLESS(k >= 0 && static_cast<std::size_t>(k) < planar.regions.size(),
                         "isFlatPatchSet: planar region ", k, " out of range (",
                         planar.regions.size(), " regions)");
    const PlanarRegion& region = planar.regions[static_cast<std::size_t>(k)];
    if (region.count >= params.min_patch_points && !(region.rms_m <= max_rms_m)) return false;
  }
  return patches.size() < 2 || isFlatUnion(planar, patches, max_rms_m);
}

}  // namespace artisan::modeling
