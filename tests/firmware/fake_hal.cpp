// A fake hal.h for the host tests of fw_app.c: plain in-memory state the tests set and inspect.
#include "fake_hal.hpp"

#include <algorithm>

FakeHal g_hal;

extern "C" {
void hal_init(void) { g_hal.inits++; }
uint8_t hal_joint_id(void) { return g_hal.id; }
// Frames the fake's RX bytes with the core's own finder, as the chip's ISR does with the same step.
uint8_t hal_uart_rx_frame(dc_frame* f, uint8_t* buf) {
    while (!g_hal.rx.empty()) {
        uint8_t b = g_hal.rx.front();
        g_hal.rx.pop_front();
        g_hal.rx_seen = true;
        if (dc_parser_push(&g_hal.parser, b, f)) {
            std::copy(f->bytes, f->bytes + f->length, buf);
            f->bytes = buf;
            return 1;
        }
    }
    return 0;
}
void hal_uart_rx_frame_done(void) {
    g_hal.frames_done++;
    g_hal.listen_at_done = g_hal.listen;
}
void hal_uart_rx_listen(uint8_t others) {
    g_hal.listen = others;
}
uint8_t hal_uart_rx_activity(void) {
    bool a = g_hal.rx_seen || !g_hal.rx.empty();
    g_hal.rx_seen = false;
    return a ? 1 : 0;
}
void hal_uart_tx_attach(fw_ring* ring) { g_hal.tx_ring = ring; }
void hal_uart_tx_kick(void) {
    while (g_hal.tx_ready && g_hal.tx_ring && fw_ring_count(g_hal.tx_ring)) g_hal.tx.push_back(fw_ring_pop(g_hal.tx_ring));
}
void hal_pwm_set(uint16_t duty) { g_hal.duty = duty; }
void hal_bridge_set(uint8_t pins) { g_hal.bridge = pins; }
uint16_t hal_counter_cw(void) { return g_hal.cw; }
uint16_t hal_counter_ccw(void) { return g_hal.ccw; }
uint8_t hal_ticks_elapsed(void) {
    uint8_t n = static_cast<uint8_t>(g_hal.ticks);
    g_hal.ticks = 0;
    return n;
}
void hal_watchdog_kick(void) { g_hal.kicks++; }
}
