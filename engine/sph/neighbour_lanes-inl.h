// What the SIMD pair passes (density_eos.cpp, forces_eq28.cpp) do with a vector's worth of
// neighbours: load their records and transpose them, take the minimum-image differences to
// them (BoxLanes, ImageDifference: the lane-wise PeriodicBox::image, d - L nearbyint(d / L);
// PlainDifference for the list's interior rows, which need no image: the same bits without
// the three roundings), and the quintic kernel's clamped brackets (QuinticBrackets).
//
// The loads and transpose: field f of the neighbour in lane r ends up in
// lane r of out[f]. One contiguous load per record (or per part of it) and log2(F) rounds of
// ConcatEven/ConcatOdd, instead of one gather per field: a record is a cache line (F = 8) or
// half of one (F = 4), so the loads touch what the gathers touched, in fewer instructions.
//
// Two and four lanes (SSE4 and the portable EMU128; AVX2) take the classic transposes
// instead: pairs of fields interleaved (2 x 2), or four fields of four records interleaved
// within each 128-bit half and the halves combined (4 x 4): 2 and 8 shuffles for what the
// rounds below do in 2 log2(F) and 4 log2(F).
//
// Why the rounds are right for a lane count N that divides F or is 2F: the N records, laid end to
// end, form an array A[r F + f]; the loads fill out[0..F) with consecutive pieces of A, N
// elements each. Each round splits the whole array into its even and then its odd elements,
// keeping their order; round k sorts on bit k of f, so after log2(F) rounds element (r, f)
// sits at position f N + r: vector f, lane r. (tests/unit/test_sph_simd.cpp compares every
// target's passes with the portable one's.)
//
// Per-target code (included inside HWY_NAMESPACE of a file compiled through
// foreach_target.h), hence the toggle guard instead of #pragma once.
#if defined(MAGCHAIN_SPH_NEIGHBOUR_LANES_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MAGCHAIN_SPH_NEIGHBOUR_LANES_INL_H
#undef MAGCHAIN_SPH_NEIGHBOUR_LANES_INL_H
#else
#define MAGCHAIN_SPH_NEIGHBOUR_LANES_INL_H
#endif

#include <hwy/highway.h>

#include <cstddef>
#include <cstdint>

#include "engine/sph/pair_pass_jobs.hpp"

// A per-vector lambda of a pass that the compiler must inline on AVX-512, where it kept
// the force pass's pair terms out of line once two loops called them (a call a vector, the
// terms through memory: 17.8 against 14.1 ms a step). On AVX2 the forced inlining made the
// force pass slower (20.5 against 18.9 ms), so the compiler decides there.
#undef MAGCHAIN_INLINE_LAMBDA
#if HWY_TARGET <= HWY_AVX3
#define MAGCHAIN_INLINE_LAMBDA __attribute__((always_inline))
#else
#define MAGCHAIN_INLINE_LAMBDA
#endif

HWY_BEFORE_NAMESPACE();
namespace magchain::sph::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The record of F doubles of the particle with list entry e (NeighbourList::kEntryScale):
// e F bytes from R, the entry as a scaled index of the address.
template <std::size_t F>
HWY_INLINE const double* RecordAt(const double* R, std::int32_t e) {
  static_assert(F * sizeof(double) % NeighbourList::kEntryScale == 0, "whole bytes an entry");
  constexpr std::int64_t kBytes = F * sizeof(double) / NeighbourList::kEntryScale;
  return reinterpret_cast<const double*>(reinterpret_cast<const char*>(R) +
                                         kBytes * static_cast<std::int64_t>(e));
}

// out[f] = field f of the records of F doubles (4 or 8) of the list entries idx[r],
// r = 0..Lanes(d)-1 (RecordAt). Each record's address is taken once, before its loads:
// written out per load, GCC computed the second half's address of each 8-double record
// apart (a copy, a shift and an lea a lane).
template <std::size_t F, class D>
HWY_INLINE void LoadRecordsTransposed(D d, const double* HWY_RESTRICT R,
                                      const std::int32_t* HWY_RESTRICT idx, hn::Vec<D> (&out)[F]) {
  static_assert(F == 4 || F == 8, "records of 4 or 8 doubles");
  constexpr std::size_t N = hn::MaxLanes(D());
  static_assert(N <= 2 * F && (F % N == 0 || N == 2 * F), "lanes divide the record or hold two");
#if HWY_TARGET == HWY_SCALAR  // one lane: the record's fields one by one
  (void)d;
  const double* rec = RecordAt<F>(R, idx[0]);
  for (std::size_t f = 0; f < F; ++f) out[f] = hn::Set(d, rec[f]);
#else
  if constexpr (N == 2) {  // SSE4, EMU128: each pair of fields is a 2 x 2 transpose
    const double* ra = RecordAt<F>(R, idx[0]);
    const double* rb = RecordAt<F>(R, idx[1]);
    for (std::size_t f = 0; f < F; f += 2) {
      const auto a = hn::LoadU(d, ra + f);
      const auto b = hn::LoadU(d, rb + f);
      out[f] = hn::InterleaveLower(d, a, b);
      out[f + 1] = hn::InterleaveUpper(d, a, b);
    }
  } else if constexpr (N == 4) {  // AVX2: each four fields are a 4 x 4 transpose
    const double* rec[4];
    for (std::size_t k = 0; k < 4; ++k) rec[k] = RecordAt<F>(R, idx[k]);
    for (std::size_t f = 0; f < F; f += 4) {
      hn::Vec<D> r[4];
      for (std::size_t k = 0; k < 4; ++k) r[k] = hn::LoadU(d, rec[k] + f);
      // Within each 128-bit half: (r0, r1) and (r2, r3) interleaved; then the halves.
      const auto t0 = hn::InterleaveLower(d, r[0], r[1]), t1 = hn::InterleaveUpper(d, r[0], r[1]);
      const auto t2 = hn::InterleaveLower(d, r[2], r[3]), t3 = hn::InterleaveUpper(d, r[2], r[3]);
      out[f] = hn::ConcatLowerLower(d, t2, t0);
      out[f + 1] = hn::ConcatLowerLower(d, t3, t1);
      out[f + 2] = hn::ConcatUpperUpper(d, t2, t0);
      out[f + 3] = hn::ConcatUpperUpper(d, t3, t1);
    }
#if HWY_TARGET <= HWY_AVX3
  } else if constexpr (N == 8) {  // AVX-512: four 4 x 4 transposes, two in each half
    // Each group of four fields: v[0] = that group of records 0 (lower half) and 2 (upper
    // half), v[1] of records 1 and 3, v[2] of 4 and 6, v[3] of 5 and 7, one 256-bit load
    // each; pairs interleaved within the 128-bit blocks, which leaves field f of records
    // (0, 1) in block 0 of t0, (2, 3) in its block 2, (4, 5) and (6, 7) in blocks 0 and 2
    // of t2; one two-source block shuffle (vshuff64x2) per field gathers them. Two shuffles
    // a field, where three rounds of two-source permutes take three.
    const hn::Half<D> dh;
    constexpr std::size_t kRec[4][2] = {{0, 2}, {1, 3}, {4, 6}, {5, 7}};  // (lower, upper)
    const double* rec[8];
    for (std::size_t r = 0; r < 8; ++r) rec[r] = RecordAt<F>(R, idx[r]);
    for (std::size_t f = 0; f < F; f += 4) {
      hn::Vec<D> v[4];
      for (std::size_t k = 0; k < 4; ++k)
        v[k] =
            hn::Combine(d, hn::LoadU(dh, rec[kRec[k][1]] + f), hn::LoadU(dh, rec[kRec[k][0]] + f));
      const auto t0 = hn::InterleaveLower(d, v[0], v[1]), t1 = hn::InterleaveUpper(d, v[0], v[1]);
      const auto t2 = hn::InterleaveLower(d, v[2], v[3]), t3 = hn::InterleaveUpper(d, v[2], v[3]);
      // Blocks (0, 2) of the first source, then of the second; blocks (1, 3) the same.
      out[f] = hn::detail::Shuffle128<_MM_PERM_CACA>(t0, t2);
      out[f + 1] = hn::detail::Shuffle128<_MM_PERM_CACA>(t1, t3);
      out[f + 2] = hn::detail::Shuffle128<_MM_PERM_DBDB>(t0, t2);
      out[f + 3] = hn::detail::Shuffle128<_MM_PERM_DBDB>(t1, t3);
    }
#endif
  } else if constexpr (N == 2 * F) {
    const hn::Half<D> dh;
    for (std::size_t m = 0; m < F; ++m)
      out[m] = hn::Combine(d, hn::LoadU(dh, RecordAt<F>(R, idx[2 * m + 1])),
                           hn::LoadU(dh, RecordAt<F>(R, idx[2 * m])));
  } else {
    for (std::size_t m = 0; m < F; ++m) {
      const std::size_t e = m * N;  // first element of A in out[m]
      out[m] = hn::LoadU(d, RecordAt<F>(R, idx[e / F]) + e % F);
    }
  }
  if constexpr (N != 2 && N != 4 && !(N == 8 && HWY_TARGET <= HWY_AVX3)) {  // the rounds
    for (std::size_t round = 1; round < F; round *= 2) {
      hn::Vec<D> w[F];
      for (std::size_t p = 0; p < F / 2; ++p) {
        w[p] = hn::ConcatEven(d, out[2 * p + 1], out[2 * p]);
        w[F / 2 + p] = hn::ConcatOdd(d, out[2 * p + 1], out[2 * p]);
      }
      for (std::size_t f = 0; f < F; ++f) out[f] = w[f];
    }
  }
#endif
}

// The periodic box's lengths and their inverses, one vector each per axis.
template <class D>
struct BoxLanes {
  hn::Vec<D> L[3], inv[3];
  BoxLanes(D d, const double (&len)[3], const double (&inv_len)[3]) {
    for (int k = 0; k < 3; ++k) {
      L[k] = hn::Set(d, len[k]);
      inv[k] = hn::Set(d, inv_len[k]);
    }
  }
};

// out = minimum image of xi - xj per axis; returns |out|^2.
template <class D, class V>
HWY_INLINE V ImageDifference(const BoxLanes<D>& box, V xi, V yi, V zi, V xj, V yj, V zj,
                             V (&out)[3]) {
  const V diff[3] = {hn::Sub(xi, xj), hn::Sub(yi, yj), hn::Sub(zi, zj)};
  for (int k = 0; k < 3; ++k)
    out[k] = hn::NegMulAdd(box.L[k], hn::Round(hn::Mul(diff[k], box.inv[k])), diff[k]);
  return hn::MulAdd(out[2], out[2], hn::MulAdd(out[1], out[1], hn::Mul(out[0], out[0])));
}

// out = xi - xj per axis, for a row that needs no image (NeighbourList::interior: the same
// bits as ImageDifference there, whose rounding gives 0); returns |out|^2.
template <class V>
HWY_INLINE V PlainDifference(V xi, V yi, V zi, V xj, V yj, V zj, V (&out)[3]) {
  out[0] = hn::Sub(xi, xj);
  out[1] = hn::Sub(yi, yj);
  out[2] = hn::Sub(zi, zj);
  return hn::MulAdd(out[2], out[2], hn::MulAdd(out[1], out[1], hn::Mul(out[0], out[0])));
}

// The minimum-image differences of a row's pairs: through the box (kImage), or plain for an
// interior row; returns |out|^2.
template <bool kImage, class D, class V>
HWY_INLINE V RowDifference(const BoxLanes<D>& box, V xi, V yi, V zi, V xj, V yj, V zj,
                           V (&out)[3]) {
  if constexpr (kImage)
    return ImageDifference(box, xi, yi, zi, xj, yj, zj, out);
  else
    return PlainDifference(xi, yi, zi, xj, yj, zj, out);
}

// A row range's view of the pairs (pair_pass_jobs.hpp's PairGeometry) in lanes: the list,
// its rows that need no image, the box and 1/h broadcast.
template <class D>
struct PairLanes {
  std::int64_t lanes;
  const NeighbourList* list;
  const std::int32_t* nb;
  const std::uint8_t* interior;
  BoxLanes<D> box;
  hn::Vec<D> inv_h;
  bool far_outer;  // PairGeometry::far_outer
  PairLanes(D d, const PairGeometry& g)
      : lanes(static_cast<std::int64_t>(hn::Lanes(d))),
        list(g.list),
        nb(g.list->neighbours().data()),
        interior(g.list->interior()),
        box(d, g.L, g.inv_L),
        inv_h(hn::Set(d, g.inv_h)),
        far_outer(g.far_outer) {}
  // The end of row i's entries that take the kernel's outer bracket alone.
  std::int64_t far_end(std::int64_t i) const {
    return far_outer ? list->far_end(i) : list->begin(i);
  }
};

// The records of the neighbours at list entries [k, k + lanes) (rec[f], as
// LoadRecordsTransposed) and their minimum-image differences r to the row's particle at
// (xi, yi, zi), through the box (kImage) or plain for an interior row; returns |r|^2.
template <std::size_t F, bool kImage, class D, class P, class V>
HWY_INLINE V LoadNeighbours(D d, const P& pl, const double* HWY_RESTRICT R, std::int64_t k, V xi,
                            V yi, V zi, V (&rec)[F], V (&r)[3]) {
  LoadRecordsTransposed<F>(d, R, pl.nb + k, rec);
  return RowDifference<kImage>(pl.box, xi, yi, zi, rec[0], rec[1], rec[2], r);
}

// The quintic kernel's outer bracket at q = r/h (engine/sph/kernel_quintic.hpp), clamped at
// zero: a = (3 - q)+, one fused multiply-add. Beyond r = 2h it is the only one not zero (the
// far entries of a row, NeighbourList::far_end).
template <class D, class V>
HWY_INLINE V QuinticOuterBracket(D d, V r, V inv_h) {
  return hn::Max(hn::NegMulAdd(r, inv_h, hn::Set(d, 3.0)), hn::Zero(d));
}

// All three brackets, each clamped at zero so that the polynomial needs no branch:
// a = (3 - q)+, b = (2 - q)+, c = (1 - q)+, each bracket k - r/h one fused multiply-add.
template <class D, class V>
HWY_INLINE void QuinticBrackets(D d, V r, V inv_h, V& a, V& b, V& c) {
  const V zero = hn::Zero(d);
  a = QuinticOuterBracket(d, r, inv_h);
  b = hn::Max(hn::NegMulAdd(r, inv_h, hn::Set(d, 2.0)), zero);
  c = hn::Max(hn::NegMulAdd(r, inv_h, hn::Set(d, 1.0)), zero);
}

}  // namespace magchain::sph::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // MAGCHAIN_SPH_NEIGHBOUR_LANES_INL_H
