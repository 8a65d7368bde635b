// A fake hal.h for the host tests of fw_app.c: plain in-memory state the tests set and inspect.
#include "fake_hal.hpp"

FakeHal g_hal;

extern "C" {
void hal_init(void) { g_hal.inits++; }
uint8_t hal_joint_id(void) { return g_hal.id; }
uint8_t hal_uart_rx_count(void) { return static_cast<uint8_t>(g_hal.rx.size() > 255 ? 255 : g_hal.rx.size()); }
uint8_t hal_uart_rx_pop(void) {
    uint8_t b = g_hal.rx.front();
    g_hal.rx.pop_front();
    return b;
}
uint8_t hal_uart_tx_ready(void) { return g_hal.tx_ready; }
void hal_uart_tx(uint8_t byte) {
    g_hal.tx.push_back(byte);
    g_hal.bus_driven = true;
}
void hal_uart_tx_idle(void) { g_hal.bus_driven = false; }
void hal_pwm_set(uint16_t duty) { g_hal.duty = duty; }
void hal_bridge_set(uint8_t pins) { g_hal.bridge = pins; }
uint16_t hal_counter_cw(void) { return g_hal.cw; }
uint16_t hal_counter_ccw(void) { return g_hal.ccw; }
uint8_t hal_tick_elapsed(void) {
    if (g_hal.tick) {
        g_hal.tick = false;
        return 1;
    }
    return 0;
}
}
