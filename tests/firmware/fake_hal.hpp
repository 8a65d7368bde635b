#pragma once
#include <cstdint>
#include <deque>
#include <vector>

#include "hal.h"

inline dc_parser make_parser() {
    dc_parser p;
    dc_parser_init(&p);
    return p;
}

struct FakeHal {
    uint8_t id = 3;
    std::deque<uint8_t> rx;  // bytes on the bus, framed by hal_uart_rx_frame
    dc_parser parser = make_parser();
    bool rx_seen = false;
    std::vector<uint8_t> tx;
    uint8_t tx_ready = 1;   // 0: the transmitter is busy, hal_uart_tx_kick sends nothing
    fw_ring* tx_ring = nullptr;  // attached by fw_app_init
    uint16_t duty = 0xFFFF;  // not yet set
    uint8_t bridge = 0xFF;   // not yet set
    uint16_t cw = 0, ccw = 0;
    int ticks = 0;       // elapsed ticks the next hal_ticks_elapsed() reports
    int kicks = 0;       // watchdog kicks
    int inits = 0;
    int frames_done = 0;  // hal_uart_rx_frame_done calls
    uint8_t listen = 0xFF;  // the last hal_uart_rx_listen argument (0xFF: never called)
    uint8_t listen_at_done = 0xFF;  // g_hal.listen when the last frame was done
};

extern FakeHal g_hal;
