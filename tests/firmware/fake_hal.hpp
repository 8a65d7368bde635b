#pragma once
#include <cstdint>
#include <deque>
#include <vector>

#include "hal.h"

struct FakeHal {
    uint8_t id = 3;
    std::deque<uint8_t> rx;
    std::vector<uint8_t> tx;
    uint8_t tx_ready = 1;
    bool bus_driven = false;
    uint16_t duty = 0xFFFF;  // not yet set
    uint8_t bridge = 0xFF;   // not yet set
    uint16_t cw = 0, ccw = 0;
    bool tick = false;
    int inits = 0;
};

extern FakeHal g_hal;
