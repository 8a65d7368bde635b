/* Products for the control tick, built from 8x8 -> 16-bit products.
 *
 * Why: SDCC's pic16 port compiles a 32-bit `*` into a call of its library __mullong (270 cycles
 * with the call, measured in gpsim), but an unsigned char times an unsigned char into one MULWF
 * (1 cycle, the PIC18's hardware multiplier). Every product here is such a pair of bytes.
 *
 * Why macros: SDCC 4.2 emits a body for every `static inline` function besides inlining it (1 KB
 * of flash for these, which the image does not have), declares a C99 `inline` one global without
 * defining it (gpasm fails), and a call costs more than the product (arguments on the software
 * stack, saved registers). Each macro is a statement that assigns its result to `r`; its operands
 * are read more than once, so they must be plain variables.
 *
 * The results are exact: the full product, or its low 32 bits where the name says so, the same
 * bits as `*`. tests/firmware/fw_mul_test.cpp checks them against the plain product over the
 * ranges the control tick uses. Portable C99: the host simulator and the host tests run them. */
#ifndef ARMKIT_FW_MUL_H
#define ARMKIT_FW_MUL_H

#include <stdint.h>

/* The 8x8 product: (uint8_t)x * (uint8_t)y is one MULWF on the PIC18 with its 16-bit result (at
 * most 255 x 255). Not (uint16_t)(uint8_t)x * ...: a 16-bit operand makes SDCC call __mulint. */
#define FW_MUL8(x, y) ((uint16_t)((uint8_t)(x) * (uint8_t)(y)))

/* r (uint32_t) = a * b for uint16_t a, b, exact: the four 8x8 products summed by columns. The
 * middle column (bits 8..15 and their carry) is the upper byte of the low product plus the lower
 * bytes of the two middle ones, at most 3 x 255. */
#define FW_MUL_U16(r, a, b)                                                                          \
    do {                                                                                             \
        uint16_t fw_lo_ = FW_MUL8(a, b);                                                             \
        uint16_t fw_m1_ = FW_MUL8(a, (b) >> 8);                                                      \
        uint16_t fw_m2_ = FW_MUL8((a) >> 8, b);                                                      \
        uint16_t fw_hi_ = FW_MUL8((a) >> 8, (b) >> 8);                                               \
        uint16_t fw_mid_ = (uint16_t)((fw_lo_ >> 8) + (uint8_t)fw_m1_ + (uint8_t)fw_m2_);            \
        fw_hi_ = (uint16_t)(fw_hi_ + (fw_m1_ >> 8) + (fw_m2_ >> 8) + (fw_mid_ >> 8));                \
        (r) = ((uint32_t)fw_hi_ << 16) | (uint16_t)((uint16_t)(fw_mid_ << 8) | (uint8_t)fw_lo_);     \
    } while (0)

/* r (uint32_t) = a * b modulo 2^32 for uint32_t a, uint16_t b: seven 8x8 products (the upper
 * half of a contributes only the low 16 bits of its product with b). */
#define FW_MUL_U32_U16(r, a, b)                                                                      \
    do {                                                                                             \
        uint16_t fw_ah_ = (uint16_t)((a) >> 16);                                                     \
        uint16_t fw_al_ = (uint16_t)(a);                                                             \
        uint16_t fw_top_ = (uint16_t)(FW_MUL8(fw_ah_, b) +                                          \
                                      (uint16_t)((uint16_t)(FW_MUL8(fw_ah_, (b) >> 8) +              \
                                                            FW_MUL8(fw_ah_ >> 8, b)) << 8));         \
        FW_MUL_U16(r, fw_al_, b);                                                                    \
        (r) += (uint32_t)fw_top_ << 16;                                                              \
    } while (0)

/* r (int32_t) = e * k for int16_t e, uint16_t k, exact for all of them (|e k| <= 32768 x 65535,
 * below 2^31). */
#define FW_MUL_S16_U16(r, e, k)                                                                      \
    do {                                                                                             \
        uint8_t fw_neg_ = (e) < 0;                                                                   \
        uint16_t fw_e_ = fw_neg_ ? (uint16_t)(0u - (uint16_t)(e)) : (uint16_t)(e);                   \
        uint32_t fw_p_;                                                                              \
        FW_MUL_U16(fw_p_, fw_e_, k);                                                                 \
        (r) = fw_neg_ ? -(int32_t)fw_p_ : (int32_t)fw_p_;                                            \
    } while (0)

/* r (int32_t) = x * k modulo 2^32, the bits of (int32_t)((uint32_t)x * k), for int32_t x and
 * uint32_t k: by seven 8x8 products when |x| or k is below 2^16 (the factors commute), else by
 * the library multiply (never in the control tick: fw_control says why). */
#define FW_MUL_S32_U32(r, x, k)                                                                      \
    do {                                                                                             \
        uint8_t fw_neg_ = (x) < 0;                                                                   \
        uint8_t fw_wide_ = 0;                                                                        \
        uint32_t fw_a_ = fw_neg_ ? 0u - (uint32_t)(x) : (uint32_t)(x);                               \
        uint32_t fw_q_;                                                                              \
        uint16_t fw_b_ = 0;                                                                          \
        if ((uint16_t)((k) >> 16) == 0u) {                                                           \
            fw_b_ = (uint16_t)(k);                                                                   \
        } else if ((uint16_t)(fw_a_ >> 16) == 0u) {                                                  \
            fw_b_ = (uint16_t)fw_a_;                                                                 \
            fw_a_ = (k);                                                                             \
        } else {                                                                                     \
            fw_wide_ = 1;                                                                            \
        }                                                                                            \
        if (fw_wide_) {                                                                              \
            fw_q_ = fw_a_ * (k);                                                                     \
        } else {                                                                                     \
            FW_MUL_U32_U16(fw_q_, fw_a_, fw_b_);                                                     \
        }                                                                                            \
        (r) = fw_neg_ ? (int32_t)(0u - fw_q_) : (int32_t)fw_q_;                                      \
    } while (0)

#endif
