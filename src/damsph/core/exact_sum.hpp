// An exact sum of doubles: every value is added without rounding into a
// fixed-point accumulator that spans the whole double range (limbs of 32
// bits, from 2^-1074 up), and rounded once when read. Integer additions are
// associative, so the sum is the same bits whatever the order of the values,
// the thread that adds them or the rank that holds them: partial sums of
// several ranks combine by adding their limbs (Ranks::sum).
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <span>

namespace damsph {

class ExactSum {
 public:
  // Limb k weighs 2^(32 k - 1074); a double's 53 bits shifted by up to 31
  // span three limbs, and the top one takes the carries.
  static constexpr std::size_t limbs = 67;

  void add(double x) {
    const auto bits = std::bit_cast<std::uint64_t>(x);
    const auto biased = static_cast<int>((bits >> 52) & 0x7ff);
    std::uint64_t mant = bits & ((std::uint64_t{1} << 52) - 1);
    if (biased == 0x7ff) {  // inf or NaN: the sum is not finite
      ++limb_[limbs];
      return;
    }
    int shift = 0;  // x = +-mant 2^(shift - 1074)
    if (biased == 0) {
      if (mant == 0) return;
    } else {
      mant |= std::uint64_t{1} << 52;
      shift = biased - 1;
    }
    const auto k = static_cast<std::size_t>(shift >> 5);
    // mant 2^r (r < 32, under 2^85) as three 32-bit limbs, in 64-bit steps.
    const int r = shift & 31;
    const std::uint64_t a = (mant & 0xffffffffu) << r;        // < 2^64
    const std::uint64_t b = ((mant >> 32) << r) + (a >> 32);  // < 2^53
    const auto p0 = static_cast<std::int64_t>(a & 0xffffffffu);
    const auto p1 = static_cast<std::int64_t>(b & 0xffffffffu);
    const auto p2 = static_cast<std::int64_t>(b >> 32);
    const std::int64_t s = (bits >> 63) != 0 ? -1 : 1;
    limb_[k] += s * p0;
    limb_[k + 1] += s * p1;
    limb_[k + 2] += s * p2;
    // Each add moves a limb by less than 2^32: normalise before 2^31 of them.
    if (++adds_ == (std::uint32_t{1} << 31) - 1) normalize();
  }

  ExactSum& operator+=(const ExactSum& o) {
    normalize();
    ExactSum b = o;
    b.normalize();
    for (std::size_t k = 0; k <= limbs; ++k) limb_[k] += b.limb_[k];
    adds_ = 1;
    return *this;
  }

  // Carries propagated: limbs 0 .. limbs - 2 in [0, 2^32), the top signed.
  // The form is unique for a value, so value() depends on the value only.
  void normalize() {
    for (std::size_t k = 0; k + 1 < limbs; ++k) {
      const std::int64_t carry = limb_[k] >> 32;  // floor division
      limb_[k] -= carry * (std::int64_t{1} << 32);
      limb_[k + 1] += carry;
    }
    adds_ = 0;
  }

  // The sum, rounded to a double (NaN if a value was not finite).
  double value() const {
    ExactSum a = *this;
    a.normalize();
    if (a.limb_[limbs] != 0) return std::nan("");
    double sign = 1;
    if (a.limb_[limbs - 1] < 0) {  // negative: read the magnitude
      for (std::size_t k = 0; k < limbs; ++k) a.limb_[k] = -a.limb_[k];
      a.normalize();
      sign = -1;
    }
    double r = 0;
    for (std::size_t k = limbs; k-- > 0;)
      if (a.limb_[k] != 0) r += std::ldexp(static_cast<double>(a.limb_[k]), static_cast<int>(32 * k) - 1074);
    return sign * r;
  }

  // The limbs and the non-finite count, normalised, for a sum over ranks
  // (added limb by limb, then normalised again).
  std::span<std::int64_t> normalized_limbs() {
    normalize();
    return limb_;
  }

 private:
  std::array<std::int64_t, limbs + 1> limb_{};  // the last: values not finite
  std::uint32_t adds_ = 0;
};

}  // namespace damsph
