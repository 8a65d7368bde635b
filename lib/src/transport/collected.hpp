// What the attempts of one bus-master transaction have received (bus_master.cpp), shared with the
// Protocol 2.0 reply collection (bus_master_dxl2.cpp): private to the transport part.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "arm/transport/bus_master.hpp"

namespace arm::detail {

// The replies of the current attempt and the counts over all of them.
struct Collected {
    explicit Collected(size_t expected) : got(expected), have(expected) {}
    std::vector<Reply> got;  //!< got[k]: the reply to expected[k] when have[k]
    std::vector<bool> have;
    size_t received = 0;
    //! 2.0 broadcast PING: every servo heard, over all attempts (a retry after a collision adds
    //! the servos it hears to those already heard).
    std::vector<Reply> every;
    std::vector<std::uint8_t> rx;  //!< bytes read and not yet taken
    size_t echo_left = 0, echo_pos = 0;  //!< the adapter's echo of the request still to come
    bool echo_bad = false;
    bool corrupt_in_attempt = false;
    int total_corrupt = 0, total_echoes = 0, wrong_shape = 0, request_corrupt = 0;

    void start_attempt(size_t echo_bytes) {
        rx.clear();
        std::fill(have.begin(), have.end(), false);
        received = 0;
        echo_left = echo_bytes;
        echo_pos = 0;
        echo_bad = false;
        corrupt_in_attempt = false;
    }
    int missing_id(std::span<const ExpectedReply> expected) const {
        for (size_t k = 0; k < expected.size(); ++k)
            if (!have[k]) return expected[k].id;
        return -1;
    }
};

//! The reply still awaited from `id`, or expected.size() when none is.
inline size_t awaited_from(int id, std::span<const ExpectedReply> expected, const Collected& c) {
    for (size_t k = 0; k < expected.size(); ++k)
        if (!c.have[k] && expected[k].id == id) return k;
    return expected.size();
}

//! Whether the request calls for the open-ended replies of a 2.0 broadcast PING.
inline bool open_ended(std::span<const ExpectedReply> expected) {
    return expected.size() == 1 && expected[0].every_id;
}

//! Protocol 2.0: takes every whole packet off the front of `c.rx` (a byte that starts none is
//! dropped), accepting the statuses `expected` calls for.
void take_replies_dxl2(std::span<const std::uint8_t> request, std::span<const ExpectedReply> expected,
                       Collected& c);

//! The replies accepted so far, in request order: a 2.0 fast read's combined reply split into one
//! Reply per slot, a broadcast PING's statuses in id order.
std::vector<Reply> accepted_replies(std::span<const ExpectedReply> expected, const Collected& c);

}  // namespace arm::detail
