/* The port interface: what a chip (firmware/port/<chip>/) implements for firmware/core/fw_app.c.
 * Host tests implement it with a fake (tests/firmware/fake_hal.cpp). One controller per chip, so
 * the port may keep its state in file-scope variables; the core itself has none. */
#ifndef ARMKIT_HAL_H
#define ARMKIT_HAL_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Clock, pins, EUSART (115200 8N1), PWM (10-bit, ~20 kHz), the two counters, the 1 kHz tick;
 * leaves the bridge in its stop state with duty 0 and enables the UART RX interrupt. */
void hal_init(void);

/** Controller ID 1..12 of this board (build option FW_JOINT_ID on the PIC18F4520 port). */
uint8_t hal_joint_id(void);

/** Received bytes waiting in the port's RX ring (filled by the UART RX interrupt). */
uint8_t hal_uart_rx_count(void);
/** Oldest received byte; only when hal_uart_rx_count() > 0. */
uint8_t hal_uart_rx_pop(void);
/** 1 when the transmitter can take a byte now. */
uint8_t hal_uart_tx_ready(void);
/** Send one byte (takes the bus: drives the half-duplex transceiver's driver enable). */
void hal_uart_tx(uint8_t byte);
/** Nothing more to send: release the bus once the last byte has left the shift register. */
void hal_uart_tx_idle(void);

/** PWM duty 0..1023 of 1024 (CCPR1L:CCP1CON<5:4> with PR2 = 255). */
void hal_pwm_set(uint16_t duty);
/** Bridge pins: bit 0 = A, 1 = B, 2 = C, 3 = D (FW_BRIDGE_* in core/fw_joint.h). */
void hal_bridge_set(uint8_t pins);

/** The hardware counter of decoded CW pulses (16-bit, free running, wraps). */
uint16_t hal_counter_cw(void);
/** The hardware counter of decoded CCW pulses (16-bit, free running, wraps). */
uint16_t hal_counter_ccw(void);

/** 1 once per control tick (1 kHz) since the last call, else 0; clears the tick. */
uint8_t hal_tick_elapsed(void);

#ifdef __cplusplus
}
#endif

#endif
