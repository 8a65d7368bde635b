/* One DC joint controller (thesis 2.2.3, 4.1, 4.2): DC protocol execution, arm-packet reply
 * slots, 32-bit position counting from two 16-bit CW/CCW counters, and the position controller.
 *
 * Portable C99, no chip header and NO globals: all state lives in an fw_joint the caller owns, so
 * the host simulator can run 12 controllers in one process. The chip (firmware/port/pic18f4520)
 * runs exactly this source through fw_app.c and hal.h.
 *
 * Use:
 *   fw_config c; fw_config_default(&c, id, gear_ratio, encoder_cpr, motor_rpm);
 *   fw_joint j;  fw_init(&j, &c, cw_counter, ccw_counter);
 *   every byte on the bus that THIS controller did not send: fw_uart_rx_byte(&j, b)
 *     (requests from the host and the replies of other controllers: the arm-packet reply slots
 *     need to hear the reply of the joint named before this one)
 *   while (fw_uart_tx_pending(&j)) send(fw_uart_tx_pop(&j));
 *   every 1 ms (FW_TICK_HZ): fw_control_tick(&j, cw_counter, ccw_counter)
 *   drive the motor with fw_duty(&j) (0..1023 of 1024) and fw_bridge(&j) (FW_BRIDGE_*).
 */
#ifndef ARMKIT_FW_JOINT_H
#define ARMKIT_FW_JOINT_H

#include <stdint.h>

#include "dc_proto.h"
#include "fw_ring.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FW_TICK_HZ 1000u   /* control tick rate [Hz]; the slot timing and gains assume it */
#define FW_DUTY_MAX 1023u  /* 10-bit PWM (CCPR1L:CCP1CON<5:4>), 1024 = 100 % with PR2 = 255 */

/* Bridge pins, one bit each (thesis 2.2.3 truth table). */
#define FW_PIN_A 0x01u
#define FW_PIN_B 0x02u
#define FW_PIN_C 0x04u
#define FW_PIN_D 0x08u
#define FW_BRIDGE_CW (FW_PIN_A | FW_PIN_B)   /* A=1 B=1 C=0 D=0: forward, counts grow */
#define FW_BRIDGE_CCW (FW_PIN_C | FW_PIN_D)  /* A=0 B=0 C=1 D=1: reverse, counts fall */
#define FW_BRIDGE_STOP (FW_PIN_B | FW_PIN_D) /* A=0 B=1 C=0 D=1: stop (brake) */

/** Per-joint constants (Table 2.3) and protection limits. Positions in 0.5 deg units. */
typedef struct {
    uint8_t id;               /* controller ID 1..12 (1-6 right arm, 7-12 left) */
    uint16_t gear_ratio;      /* motor turns per joint turn, e.g. 415 */
    uint16_t encoder_cpr;     /* encoder cycles per motor turn (500 HEDS-5500, 512 IE2-512); x4 decoded */
    uint16_t motor_rpm;       /* motor no-load speed [rpm]: SPEED 127 = this speed at the motor */
    uint16_t zero_pos;        /* position reported at power-up (counters read as the joint zero), 360 */
    uint16_t pos_min;         /* WRITE goals below are rejected (ERR 01); also the limit trip */
    uint16_t pos_max;         /* WRITE goals above are rejected (ERR 01); also the limit trip */
    uint16_t following_limit; /* |setpoint - position| above this trips the motor off (ERR 40) */
    uint8_t slot_ticks;       /* arm reply slot [ticks]: 2 ms at 115200 baud, scale with baud */
} fw_config;

/** Arm-packet reply schedule (docs/dc-protocol.md section 6, armkit-protocols(7) "Arm packets"). Every controller follows the
 * schedule of every arm packet it hears, named in it or not, to its end: a packet that arrives
 * while one is running waits (queued) until every slot of the running one is over, so all
 * controllers start its slots at the same moment and the replies of back-to-back packets come
 * out exactly as if the host had waited between them. */
typedef struct {
    uint8_t running;    /* 1 while a slot of this schedule is still to come */
    uint8_t active;     /* 1 while this controller still owes its reply in it */
    uint8_t count;      /* controllers named in the packet */
    uint8_t mine;       /* index of this controller in the packet order (valid when active) */
    uint8_t cur;        /* index of the controller whose reply is expected now */
    uint8_t begun;      /* 1 once a byte was heard in the current slot */
    uint8_t err;        /* error bits of this controller's own entry */
    uint16_t deadline;  /* tick at which the current slot ends if no byte extends it */
    uint8_t order[DC_ARM_MAX_JOINTS];
} fw_arm_sched;

/** The whole controller state. Treat the fields as read-only outside firmware/core. */
typedef struct {
    fw_config cfg;
    /* derived from cfg by fw_init */
    uint32_t counts_per_rev;  /* x4 counts per joint turn = gear_ratio * encoder_cpr * 4 */
    int32_t full_q8;          /* counts per tick at SPEED 127, Q8 (x256) */
    int32_t kp_q16;           /* duty per count of position error, Q16 */
    int32_t ff_q16;           /* feed-forward: duty per (counts per tick, Q8), Q16 */
    int32_t cpu_q8;           /* counts per 0.5 deg unit, Q8 (830000 * 256 / 720 for shoulder pitch) */
    int32_t vstep_q8;         /* setpoint speed of SPEED 1 [counts per tick, Q8] = full / 127 */
    int32_t acc_q8;           /* setpoint acceleration limit [counts per tick per tick, Q8]: full speed in 16 ticks */
    int32_t deadband;         /* counts: half a 0.5 deg unit; inside it at the goal = stop */
    int32_t trip_lo, trip_hi; /* counts: limit trip beyond pos_min/pos_max by the following limit */
    int32_t follow_counts;    /* following_limit in counts */
    /* counting */
    uint16_t last_cw, last_ccw; /* hardware counter values at the previous tick */
    int32_t counts;             /* 32-bit position [x4 counts], 0 = zero_pos */
    int32_t pos_q;              /* floor((counts * 720 + cpr / 2) / cpr): position - zero_pos [0.5 deg] */
    int32_t pos_r;              /* the remainder of that division, 0 <= pos_r < cpr */
    uint16_t cw_wraps, ccw_wraps; /* 16-bit counter wraps seen (diagnostic) */
    /* control */
    uint8_t enabled;     /* 0: PWM off, bridge stop */
    uint8_t following;   /* 1: latched following error / limit trip (ERR 40) until the next enable */
    uint8_t at_goal;     /* 1 while holding inside the deadband at the goal */
    int32_t goal;        /* counts */
    int32_t goal_q8;     /* goal [counts, Q8], kept with goal so the tick does not multiply */
    int32_t sp_q8;       /* trajectory setpoint [counts, Q8] */
    int32_t v_q8;        /* setpoint velocity [counts per tick, Q8] */
    int32_t a_q8;        /* setpoint velocity change in the last tick [counts per tick per tick, Q8] */
    int32_t vmax_q8;     /* commanded speed limit [counts per tick, Q8] */
    int32_t i_q16;       /* integral term [duty, Q16] */
    int16_t out;         /* last signed duty -1023..1023 */
    uint16_t duty;       /* 0..1023 */
    uint8_t bridge;      /* FW_BRIDGE_* */
    /* protocol */
    uint16_t now;        /* tick counter (wraps) */
    dc_parser parser;
    fw_ring tx;
    fw_arm_sched arm;      /* the running schedule */
    fw_arm_sched arm_next; /* an arm packet heard while `arm` runs: starts when `arm` ends */
    uint8_t arm_dropped;   /* arm packets replaced in the queue by a later one (diagnostic) */
    uint16_t rx_frames;  /* frames addressed to this controller and executed (diagnostic) */
} fw_joint;

/** Fill a config with the defaults: zero 360, limits 0..720, following limit 20 (10 deg), slot 2 ms. */
void fw_config_default(FW_DATA fw_config *c, uint8_t id, uint16_t gear_ratio, uint16_t encoder_cpr, uint16_t motor_rpm);

/** Start a controller: motor disabled, position zero_pos at the given counter values.
 * Returns 1, or 0 when the config is unusable (id not 1..12, zero gear/cpr/rpm, limits disordered). */
uint8_t fw_init(FW_DATA fw_joint *j, const FW_DATA fw_config *c, uint16_t cw_count, uint16_t ccw_count);

/** One byte heard on the bus (UART RX ISR on the chip). Feed every byte this controller did not send
 * itself: host requests and the status replies of the other controllers. */
void fw_uart_rx_byte(FW_DATA fw_joint *j, uint8_t byte);

/** fw_uart_rx_byte in two parts, for a port that frames in its receive interrupt (with the same
 * finder, dc_step_body.h): every received byte (or a batch of them) calls fw_uart_rx_activity,
 * and every complete frame, in order, fw_uart_rx_frame. */
void fw_uart_rx_activity(FW_DATA fw_joint *j);
void fw_uart_rx_frame(FW_DATA fw_joint *j, const FW_DATA dc_frame *f);

/** 1 while frames addressed to other controllers matter to this one: it follows an arm packet's
 * reply slots, each ended by the reply of the controller named in it. Otherwise such a frame
 * does nothing here, and a port that frames in its ISR may drop it unqueued (hal.h). */
uint8_t fw_uart_rx_wants_others(const FW_DATA fw_joint *j);

/** Most reply bytes one frame can queue: a status reply, and an arm reply whose slot it opens
 * (the last of one packet's and the first of the next packet's). */
#define FW_REPLIES_PER_FRAME_MAX 16u

/** Bytes the TX ring can take now. */
uint8_t fw_uart_tx_room(const FW_DATA fw_joint *j);

/** Bytes waiting to be transmitted. */
uint8_t fw_uart_tx_pending(const FW_DATA fw_joint *j);
/** Next byte to transmit; only when fw_uart_tx_pending() > 0. */
uint8_t fw_uart_tx_pop(FW_DATA fw_joint *j);

/** The 1 kHz control tick with the two hardware counters (CW pulses, CCW pulses; 16-bit, wrapping;
 * each may advance at most 65535 between ticks). Updates counts, reply slots and the outputs. */
void fw_control_tick(FW_DATA fw_joint *j, uint16_t cw_count, uint16_t ccw_count);

uint16_t fw_duty(const FW_DATA fw_joint *j);    /**< PWM duty 0..1023 (of 1024) */
uint8_t fw_bridge(const FW_DATA fw_joint *j);   /**< bridge pins FW_PIN_A..D (FW_BRIDGE_CW / CCW / STOP) */
int32_t fw_counts(const FW_DATA fw_joint *j);   /**< extended position [x4 counts], 0 at zero_pos */
uint16_t fw_position(const FW_DATA fw_joint *j); /**< present position [0.5 deg units], clamped to 0..720 */
uint8_t fw_state_bits(const FW_DATA fw_joint *j); /**< ERR state bits: 20 disabled, 40 following error */

/** Counts for a position in 0.5 deg units (rounded half away from zero) and back (rounded half
 * up, clamped to 0..720). */
int32_t fw_units_to_counts(const FW_DATA fw_joint *j, uint16_t pos);
uint16_t fw_counts_to_units(const FW_DATA fw_joint *j, int32_t counts);

#ifdef __cplusplus
}
#endif

#endif
