// Appending text to the printers' buffer without fmt's format-string machinery: the decoders
// print millions of numbers a second (docs/performance.md), and a format string parsed per
// field cost more than the rest of a 2.0 line together. Each writer gives the characters fmt
// gives for the same value ("{}" for integers, "{:.Nf}" for put_fixed), and the unit tests hold
// them to fmt.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace arm::text::put_text {

using Buf = fmt::memory_buffer;

// Copies n bytes: names and literals are short, so two overlapping fixed-size moves instead of
// a memcpy call (never reads or writes outside the n bytes).
inline __attribute__((always_inline)) void copy_short(char* to, const char* from, size_t n) {
    if (n > 32) {
        std::memcpy(to, from, n);
    } else if (n >= 16) {
        char a[16], b[16];
        std::memcpy(a, from, 16);
        std::memcpy(b, from + n - 16, 16);
        std::memcpy(to, a, 16);
        std::memcpy(to + n - 16, b, 16);
    } else if (n >= 8) {
        uint64_t a, b;
        std::memcpy(&a, from, 8);
        std::memcpy(&b, from + n - 8, 8);
        std::memcpy(to, &a, 8);
        std::memcpy(to + n - 8, &b, 8);
    } else if (n >= 4) {
        uint32_t a, b;
        std::memcpy(&a, from, 4);
        std::memcpy(&b, from + n - 4, 4);
        std::memcpy(to, &a, 4);
        std::memcpy(to + n - 4, &b, 4);
    } else if (n > 0) {
        // 1..3 bytes as three (possibly the same) stores: a loop here GCC turns back into a
        // memmove call.
        const char a = from[0], b = from[n / 2], c = from[n - 1];
        to[0] = a;
        to[n / 2] = b;
        to[n - 1] = c;
    }
}

// Appends without a library call per piece: inlined, a literal's copy has a constant size.
inline __attribute__((always_inline)) void put(Buf& out, std::string_view s) {
    const size_t n = out.size();
    out.resize(n + s.size());
    copy_short(out.data() + n, s.data(), s.size());
}

// An unsigned integer in decimal, as fmt's "{}".
inline __attribute__((always_inline)) void put_u(Buf& out, uint64_t v) {
    char tmp[20];
    char* e = tmp + sizeof tmp;
    char* p = e;
    do {
        *--p = char('0' + v % 10);
        v /= 10;
    } while (v);
    const size_t n = out.size(), k = size_t(e - p);
    out.resize(n + k);
    copy_short(out.data() + n, p, k);
}

// A signed integer in decimal, as fmt's "{}" ("-5").
inline void put_i(Buf& out, int64_t v) {
    if (v < 0) out.push_back('-');
    // The magnitude in unsigned arithmetic, so that INT64_MIN has one too.
    put_u(out, v < 0 ? 0 - static_cast<uint64_t>(v) : static_cast<uint64_t>(v));
}

// Two upper-case hex digits, as fmt's "{:02X}" of a byte.
inline void put_hex2(Buf& out, uint8_t b) {
    static constexpr char kDigits[] = "0123456789ABCDEF";
    out.push_back(kDigits[b >> 4]);
    out.push_back(kDigits[b & 0xF]);
}

//! `x` with `Decimals` digits after the point (1, 2 or 3): the characters fmt's "{:.1f}",
//! "{:.2f}" or "{:.3f}" writes, which are the exact value rounded to nearest. Integer
//! arithmetic when the rounding is plain; fmt itself for NaN, infinities, magnitudes of 2^31
//! units of the last digit and more, and values within 1e-6 of a last digit's tie, where the
//! product x * 10^Decimals may have rounded across it.
template <int Decimals>
inline void put_fixed(Buf& out, double x) {
    static_assert(Decimals >= 1 && Decimals <= 3);
    constexpr uint64_t kPow10 = Decimals == 1 ? 10 : Decimals == 2 ? 100 : 1000;
    // |x| 10^d differs from the exact product by at most half an ulp: 2^-23 below 2^31, far
    // inside the 1e-6 kept from the tie.
    const double scaled = std::fabs(x) * double(kPow10);
    if (scaled < 2147483648.0) {  // false for NaN too
        const double whole = std::floor(scaled);
        const double frac = scaled - whole;  // exact (Sterbenz: whole is 0 or at least scaled / 2)
        if (std::fabs(frac - 0.5) > 1e-6) {
            const uint64_t units = static_cast<uint64_t>(whole) + (frac > 0.5 ? 1 : 0);
            if (std::signbit(x)) out.push_back('-');  // fmt keeps the sign of -0.04 as "-0.0"
            put_u(out, units / kPow10);
            char digits[Decimals + 1];
            digits[0] = '.';
            uint64_t rest = units % kPow10;
            for (int i = Decimals; i >= 1; --i, rest /= 10) digits[i] = char('0' + rest % 10);
            const size_t n = out.size();
            out.resize(n + sizeof digits);
            std::memcpy(out.data() + n, digits, sizeof digits);
            return;
        }
    }
    if constexpr (Decimals == 1) fmt::format_to(fmt::appender(out), "{:.1f}", x);
    else if constexpr (Decimals == 2) fmt::format_to(fmt::appender(out), "{:.2f}", x);
    else fmt::format_to(fmt::appender(out), "{:.3f}", x);
}

}  // namespace arm::text::put_text
