// Loads the records of one vector's worth of neighbours and transposes them into one
// vector per field, for the SPH pair passes (density_eos.cpp: 4 fields, forces_eq28.cpp:
// 8 fields). Records of kFields doubles a particle, neighbour l's at base + kFields j_l;
// each record is loaded whole (one or two cache-line-aligned loads) instead of one gather
// per field. Highway per-target header: included after hwy/highway.h in each target's
// pass, in the pattern of Highway's -inl.h headers.
//
// The transpose: the loaded vectors, in order, hold the records one after the other
// (record-major). log2(kFields) rounds of ConcatEven/ConcatOdd over consecutive pairs
// each split the sequence into its even and its odd elements; after them, element
// (record r, field f) sits at f * lanes + r: vector f holds field f of every record, in
// neighbour order.
#if defined(MAGCHAIN_SPH_LOAD_RECORDS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef MAGCHAIN_SPH_LOAD_RECORDS_INL_H_
#undef MAGCHAIN_SPH_LOAD_RECORDS_INL_H_
#else
#define MAGCHAIN_SPH_LOAD_RECORDS_INL_H_
#endif

#include <hwy/highway.h>

#include <cstddef>
#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace magchain::sph::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// field[f] = field f of the records of neighbours nb[0 .. lanes). kFields is 4 or 8;
// lanes (a power of two) divides 8, or is 8 with kFields = 4 (two records a vector).
template <int kFields, class D>
HWY_INLINE void LoadRecords(D d, const double* HWY_RESTRICT base, const std::int32_t* nb,
                            hn::Vec<D>* HWY_RESTRICT field) {
  const std::size_t lanes = hn::Lanes(d);
  hn::Vec<D> v[kFields];
  if (lanes <= static_cast<std::size_t>(kFields)) {
    const std::size_t chunks = kFields / lanes;
    for (std::size_t r = 0; r < lanes; ++r) {
      const double* rec = base + static_cast<std::ptrdiff_t>(kFields) * nb[r];
      for (std::size_t c = 0; c < chunks; ++c) v[r * chunks + c] = hn::LoadU(d, rec + c * lanes);
    }
  } else {
    // Two records a vector (lanes = 2 kFields).
    const hn::Half<D> dh;
    for (int m = 0; m < kFields; ++m) {
      const double* lo = base + static_cast<std::ptrdiff_t>(kFields) * nb[2 * m];
      const double* hi = base + static_cast<std::ptrdiff_t>(kFields) * nb[2 * m + 1];
      v[m] = hn::Combine(d, hn::LoadU(dh, hi), hn::LoadU(dh, lo));
    }
  }
  for (int round = 1; round < kFields; round *= 2) {
    hn::Vec<D> w[kFields];
    for (int k = 0; k < kFields / 2; ++k) {
      w[k] = hn::ConcatEven(d, v[2 * k + 1], v[2 * k]);
      w[kFields / 2 + k] = hn::ConcatOdd(d, v[2 * k + 1], v[2 * k]);
    }
    for (int k = 0; k < kFields; ++k) v[k] = w[k];
  }
  for (int k = 0; k < kFields; ++k) field[k] = v[k];
}

}  // namespace magchain::sph::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // MAGCHAIN_SPH_LOAD_RECORDS_INL_H_
