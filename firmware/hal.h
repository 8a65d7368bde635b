/* The port interface: what a chip (firmware/port/<chip>/) implements for firmware/core/fw_app.c.
 * Host tests implement it with a fake (tests/firmware/fake_hal.cpp). One controller per chip, so
 * the port may keep its state in file-scope variables; the core itself has none. */
#ifndef ARMKIT_HAL_H
#define ARMKIT_HAL_H

#include <stdint.h>

#include "core/dc_proto.h"
#include "core/fw_ring.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Clock, pins, EUSART (115200 8N1), PWM (10-bit, ~20 kHz), the two counters, the 1 kHz tick;
 * leaves the bridge in its stop state with duty 0 and enables the UART RX interrupt. */
void hal_init(void);

/** Controller ID 1..12 of this board (build option FW_JOINT_ID on the PIC18F4520 port). */
uint8_t hal_joint_id(void);

/** The port frames received bytes itself (dc_step_body.h in its receive interrupt, so the main
 * loop does no work per byte): *f describes the oldest complete frame, its bytes in the port's
 * queue or copied into buf (DC_FRAME_MAX bytes). Returns 0 when none is waiting. The frame stays
 * valid until hal_uart_rx_frame_done, which must follow before the next hal_uart_rx_frame. */
uint8_t hal_uart_rx_frame(FW_DATA dc_frame *f, FW_DATA uint8_t *buf);
void hal_uart_rx_frame_done(void);
/** Whether frames addressed to other controllers (neither this one's ID nor broadcast) matter to
 * the core now: 1 while it follows an arm packet's reply slots (fw_uart_rx_wants_others). With 0
 * the port may drop such frames instead of queueing them, but only once every arm packet it
 * queued before has been handed out and done: the main loop calls this after each frame, before
 * hal_uart_rx_frame_done, and after the ticks. */
void hal_uart_rx_listen(uint8_t others);
/** 1 if a byte was received since the last call (the arm-packet slots need the bus activity). */
uint8_t hal_uart_rx_activity(void);

/** The ring the core queues its reply bytes in (fw_joint.tx): the port sends from it, byte by
 * byte as the transmitter frees, without the main loop touching each byte. The port is the
 * ring's only consumer from then on. */
void hal_uart_tx_attach(FW_DATA fw_ring *ring);
/** Bytes were added to the attached ring: start sending if idle. The port drives the
 * half-duplex transceiver's driver enable exactly while its bytes are on the wire: it raises it
 * as the first byte starts and drops it once the stop bit of the last one has left. */
void hal_uart_tx_kick(void);

/** PWM duty 0..1023 of 1024 (CCPR1L:CCP1CON<5:4> with PR2 = 255). */
void hal_pwm_set(uint16_t duty);
/** Bridge pins: bit 0 = A, 1 = B, 2 = C, 3 = D (FW_BRIDGE_* in core/fw_joint.h). */
void hal_bridge_set(uint8_t pins);

/** The hardware counter of decoded CW pulses (16-bit, free running, wraps). */
uint16_t hal_counter_cw(void);
/** The hardware counter of decoded CCW pulses (16-bit, free running, wraps). */
uint16_t hal_counter_ccw(void);

/** Control ticks (1 kHz) that have elapsed since the last call, counted from a free-running
 * timer: a late caller gets every tick it missed and runs them all. */
uint8_t hal_ticks_elapsed(void);

/** Restart the watchdog: the main loop calls it once per pass, so a hung loop resets the chip
 * (and a reset leaves the bridge stopped). */
void hal_watchdog_kick(void);

#ifdef __cplusplus
}
#endif

#endif
