// Two or more devices transmitting at once on the simulated line: what a UART reads from the
// colliding bytes.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace arm::sim {

//! The bytes a UART receives when `bursts` go on the line at once, modelled deterministically:
//! each burst is its 8N1 bit stream (start bit 0, eight data bits LSB first, stop bit 1, bytes
//! back to back), the k-th burst (from 0) starting k bit times after the first (real servos'
//! clocks never agree to the bit: the skew here is the smallest that shows), and the line is the
//! wired AND of the streams (a driven 0 wins over the idle 1). The receiver starts a byte at
//! each 1-to-0 edge, samples the eight data bits and the stop bit in the middle of their bit
//! times, and keeps a byte whose stop bit reads 0 (a framing error) with the bits it read, as a
//! UART hands it over. One burst comes back unchanged; identical bursts do not (the skew breaks
//! them).
std::vector<std::uint8_t> collide(std::span<const std::vector<std::uint8_t>> bursts);

}  // namespace arm::sim
