#include "fw_app.h"

#include "../hal.h"
#include "fw_table.h"

uint8_t fw_app_init(FW_DATA fw_joint *j)
{
    fw_config c;
    uint8_t ok;
    hal_init();
    ok = fw_config_for_id(&c, hal_joint_id());
    if (ok) {
        ok = fw_init(j, &c, hal_counter_cw(), hal_counter_ccw());
    }
    hal_pwm_set(0);
    hal_bridge_set(0x0Au); /* FW_BRIDGE_STOP even if the config was refused */
    return ok;
}

void fw_app_poll(FW_DATA fw_joint *j)
{
    uint8_t budget = 8; /* bytes per pass, so a long packet cannot starve the control tick */
    while (budget != 0u && hal_uart_rx_count()) {
        fw_uart_rx_byte(j, hal_uart_rx_pop());
        budget--;
    }
    if (fw_uart_tx_pending(j)) {
        if (hal_uart_tx_ready()) {
            hal_uart_tx(fw_uart_tx_pop(j));
        }
    } else {
        hal_uart_tx_idle();
    }
    if (hal_tick_elapsed()) {
        fw_control_tick(j, hal_counter_cw(), hal_counter_ccw());
        /* Duty before pins when slowing, so a reversal never sees full duty on the new side. */
        hal_pwm_set(fw_duty(j));
        hal_bridge_set(fw_bridge(j));
    }
}
