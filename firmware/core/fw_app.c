#include "fw_app.h"

#include "../hal.h"
#include "fw_table.h"

/* Frames worked off in one pass of the main loop at most: 16 frames are more than two 6-joint
 * arm packets with all their replies, and take at most 16 x 2,600 cycles (8 ms, own enabling
 * WRITEs; docs/firmware.md), twice that with the interrupts beside them: a pass stays well
 * within the tick counter's 52 ms and the watchdog's 32 ms. */
#define FW_APP_FRAMES_PER_PASS 16u

uint8_t fw_app_init(FW_DATA fw_joint *j)
{
    fw_config c;
    uint8_t ok;
    hal_init();
    ok = fw_config_for_id(&c, hal_joint_id());
    if (ok) {
        ok = fw_init(j, &c, hal_counter_cw(), hal_counter_ccw());
    }
    hal_uart_tx_attach(&j->tx);
    hal_pwm_set(0);
    hal_bridge_set(0x0Au); /* FW_BRIDGE_STOP even if the config was refused */
    return ok;
}

uint8_t fw_app_poll(FW_DATA fw_joint *j)
{
    uint8_t buf[DC_FRAME_MAX];
    dc_frame f;
    uint8_t ticks;
    uint8_t k;
    hal_watchdog_kick();
    if (hal_uart_rx_activity()) {
        fw_uart_rx_activity(j);
    }
    /* The waiting frames before the ticks: a reply's latency is the protocol's (an arm slot
     * lasts 2 ms), a tick's only delays it (the ticks catch up below). Only with room for the
     * replies a frame may cause, so a reply is never dropped: frames wait in the port's queue
     * while the transmitter catches up. At most FW_APP_FRAMES_PER_PASS of them: more wait only
     * when the line brings frames faster than they are worked off, and then the ticks and the
     * watchdog's kick still come every pass (the queue overflows and counts its losses). */
    for (k = 0; k < FW_APP_FRAMES_PER_PASS && fw_uart_tx_room(j) >= FW_REPLIES_PER_FRAME_MAX &&
                hal_uart_rx_frame(&f, buf);
         ++k) {
        fw_uart_rx_frame(j, &f);
        hal_uart_rx_listen(fw_uart_rx_wants_others(j)); /* before the frame is done: hal.h */
        hal_uart_rx_frame_done();
    }
    if (fw_uart_tx_pending(j)) {
        hal_uart_tx_kick(); /* the port takes the bytes from j->tx itself */
    }
    /* Every elapsed tick runs, also after a long pass: the tick count is the time base of the
     * reply slots and of the trajectory. */
    ticks = hal_ticks_elapsed();
    for (k = ticks; k != 0u; --k) {
        fw_control_tick(j, hal_counter_cw(), hal_counter_ccw());
        /* Duty before pins when slowing, so a reversal never sees full duty on the new side. */
        hal_pwm_set(j->duty); /* the fields, not fw_duty() and fw_bridge(): two calls less a tick */
        hal_bridge_set(j->bridge);
    }
    hal_uart_rx_listen(fw_uart_rx_wants_others(j)); /* a slot may have timed out */
    return ticks;
}
