/* One DC joint controller; see fw_joint.h. Integer arithmetic only (the PIC18 has no FPU). */
#include "fw_joint.h"

#include "fw_mul.h"

/* Setpoint approach: inside the braking distance the setpoint velocity is dist/16 per tick, an
 * exponential approach with a 16 ms time constant; the acceleration limit is full speed in 16 ms.
 * Both are near the mechanical time constants of the Faulhaber motors (about 5-15 ms). */
#ifndef FW_APPROACH_SHIFT
#define FW_APPROACH_SHIFT 4
#endif
#ifndef FW_ACCEL_SHIFT
#define FW_ACCEL_SHIFT 4
#endif
/* Proportional gain: an error of (full speed x FW_KP_TICKS ticks) of counts gives full duty. */
#ifndef FW_KP_TICKS
#define FW_KP_TICKS 20
#endif
/* Integral: adds the proportional term / 2^FW_KI_SHIFT each tick (time constant 256 ms): slow,
 * because the velocity feed-forward already carries the duty and a fast integral overshoots. */
#ifndef FW_KI_SHIFT
#define FW_KI_SHIFT 8
#endif
/* Acceleration feed-forward [ticks]: the duty leads the setpoint velocity by this much of its
 * change, to make up for the motor's mechanical time constant. 8 ms is at the low end of the
 * Faulhaber motors' range, so the lead never exceeds the real lag (no speed overshoot from it). */
#ifndef FW_TAU_SHIFT
#define FW_TAU_SHIFT 3 /* 2^3 = 8 ticks */
#endif
#define FW_E_CLAMP 32767L
/* x * 256 as a shift, modulo 2^32 like the product: SDCC calls a library multiply for `* 256L`. */
#define FW_Q8(x) ((int32_t)((uint32_t)(x) << 8))

void fw_config_default(FW_DATA fw_config *c, uint8_t id, uint16_t gear_ratio, uint16_t encoder_cpr, uint16_t motor_rpm)
{
    c->id = id;
    c->gear_ratio = gear_ratio;
    c->encoder_cpr = encoder_cpr;
    c->motor_rpm = motor_rpm;
    c->zero_pos = 360;
    c->pos_min = 0;
    c->pos_max = DC_POS_MAX;
    c->following_limit = 20;
    c->slot_ticks = 2;
}

int32_t fw_units_to_counts(const FW_DATA fw_joint *j, uint16_t pos)
{
    /* |pos - zero| * counts per unit (Q8, precomputed) instead of a division: within one count of
     * (pos - zero) * cpr / 720 (the Q8 rounding error times 360 units stays below 0.71 counts),
     * rounded half away from zero. Both are at most 720: the difference in 16 bits (see fw_count). */
    int16_t du16 = (int16_t)pos - (int16_t)j->cfg.zero_pos;
    int32_t mag;
    if (du16 < 0) {
        mag = ((int32_t)(-du16) * j->cpu_q8 + 128L) >> 8;
        return -mag;
    }
    mag = ((int32_t)du16 * j->cpu_q8 + 128L) >> 8;
    return mag;
}

uint16_t fw_counts_to_units(const FW_DATA fw_joint *j, int32_t counts)
{
    int32_t lim = (int32_t)j->counts_per_rev * 2L; /* beyond two turns the result clamps anyway */
    int32_t num;
    int32_t den;
    int32_t q;
    int32_t u;
    if (counts > lim) {
        counts = lim;
    } else if (counts < -lim) {
        counts = -lim;
    }
    /* Rounded half up, as the incremental position in fw_count keeps it:
     * floor((counts * 720 / 4 + cpr / 8) / (cpr / 4)); cpr is a multiple of 4. */
    num = counts * 180L + (int32_t)(j->counts_per_rev / 8UL);
    den = (int32_t)(j->counts_per_rev / 4UL);
    q = num / den;
    if (num < 0 && q * den != num) {
        q -= 1; /* floor, not truncation toward zero */
    }
    u = (int32_t)j->cfg.zero_pos + q;
    if (u < 0) {
        return 0;
    }
    if (u > (int32_t)DC_POS_MAX) {
        return DC_POS_MAX;
    }
    return (uint16_t)u;
}

uint8_t fw_init(FW_DATA fw_joint *j, const FW_DATA fw_config *c, uint16_t cw_count, uint16_t ccw_count)
{
    int32_t full_cpm; /* counts per minute at full speed / 1000 ticks... see below */
    if (c->id < 1u || c->id > 12u || c->gear_ratio == 0u || c->encoder_cpr == 0u || c->motor_rpm == 0u ||
        c->pos_min > c->pos_max || c->pos_max > DC_POS_MAX || c->zero_pos > DC_POS_MAX || c->slot_ticks == 0u) {
        return 0;
    }
    /* Field by field: SDCC's pic16 port turns a struct assignment into an undeclared __memcpy. */
    j->cfg.id = c->id;
    j->cfg.gear_ratio = c->gear_ratio;
    j->cfg.encoder_cpr = c->encoder_cpr;
    j->cfg.motor_rpm = c->motor_rpm;
    j->cfg.zero_pos = c->zero_pos;
    j->cfg.pos_min = c->pos_min;
    j->cfg.pos_max = c->pos_max;
    j->cfg.following_limit = c->following_limit;
    j->cfg.slot_ticks = c->slot_ticks;
    j->counts_per_rev = (uint32_t)c->gear_ratio * (uint32_t)c->encoder_cpr * 4UL;
    if (j->counts_per_rev > 2900000UL || j->counts_per_rev % 4UL != 0UL) {
        return 0; /* keeps counts * 720 inside 32 bits in fw_counts_to_units */
    }
    /* counts per tick at full speed, Q8: rpm * cpr * 4 / 60 s / 1000 ticks * 256 */
    full_cpm = (int32_t)c->motor_rpm * (int32_t)c->encoder_cpr; /* <= 65535 * 65535 / ... */
    j->full_q8 = (int32_t)(((uint32_t)full_cpm * 4UL * 256UL) / 60000UL);
    if (j->full_q8 < 256) {
        return 0; /* slower than one count per tick at full speed: the loop would not resolve it */
    }
    {
        /* kp = 1023 duty / (full counts per tick * FW_KP_TICKS), Q16; clamped so e * kp fits. */
        int32_t denom = (j->full_q8 * FW_KP_TICKS) >> 8;
        int32_t kp = (int32_t)((1023UL * 65536UL) / (uint32_t)(denom > 0 ? denom : 1));
        j->kp_q16 = kp > 65535L ? 65535L : kp;
    }
    /* Feed-forward gain: duty per (counts per tick, Q8), Q16; precomputed so the tick divides nothing. */
    j->ff_q16 = (int32_t)((1023UL * 65536UL) / (uint32_t)j->full_q8);
    j->deadband = (int32_t)(j->counts_per_rev / 1440UL);
    /* Counts per 0.5 deg unit, Q8, rounded; and the setpoint speed of one SPEED step, Q8. */
    j->cpu_q8 = (int32_t)((j->counts_per_rev * 256UL + 360UL) / 720UL);
    j->vstep_q8 = (j->full_q8 + 63L) / 127L;
    j->acc_q8 = j->full_q8 >> FW_ACCEL_SHIFT;
    if (j->deadband < 1) {
        j->deadband = 1;
    }
    j->follow_counts = (int32_t)((j->counts_per_rev * (uint32_t)c->following_limit) / 720UL);
    /* Limit trip: the measured position beyond the limits by more than the following limit. */
    j->trip_lo = fw_units_to_counts(j, c->pos_min) - j->follow_counts;
    j->trip_hi = fw_units_to_counts(j, c->pos_max) + j->follow_counts;
    j->last_cw = cw_count;
    j->last_ccw = ccw_count;
    j->counts = 0;
    j->pos_q = 0;
    j->pos_r = (int32_t)(j->counts_per_rev / 2UL);
    j->cw_wraps = 0;
    j->ccw_wraps = 0;
    j->enabled = 0;
    j->following = 0;
    j->at_goal = 0;
    j->goal = 0;
    j->goal_q8 = 0;
    j->sp_q8 = 0;
    j->v_q8 = 0;
    j->a_q8 = 0;
    j->vmax_q8 = 0;
    j->i_q16 = 0;
    j->out = 0;
    j->duty = 0;
    j->bridge = FW_BRIDGE_STOP;
    j->now = 0;
    dc_parser_init(&j->parser);
    fw_ring_init(&j->tx);
    j->arm.running = 0;
    j->arm.active = 0;
    j->arm_next.running = 0;
    j->arm_next.active = 0;
    j->arm_dropped = 0;
    j->rx_frames = 0;
    return 1;
}

uint8_t fw_uart_tx_pending(const FW_DATA fw_joint *j)
{
    return fw_ring_count(&j->tx);
}

uint8_t fw_uart_tx_room(const FW_DATA fw_joint *j)
{
    return (uint8_t)(FW_RING_SIZE - 1u - fw_ring_count(&j->tx));
}

uint8_t fw_uart_tx_pop(FW_DATA fw_joint *j)
{
    return fw_ring_pop(&j->tx);
}

uint16_t fw_duty(const FW_DATA fw_joint *j)
{
    return j->duty;
}

uint8_t fw_bridge(const FW_DATA fw_joint *j)
{
    return j->bridge;
}

int32_t fw_counts(const FW_DATA fw_joint *j)
{
    return j->counts;
}

uint16_t fw_position(const FW_DATA fw_joint *j)
{
    /* Kept up to date by fw_count without a division: q = floor((counts * 720 + cpr / 2) / cpr). */
    int32_t u = (int32_t)j->cfg.zero_pos + j->pos_q;
    if (u < 0) {
        return 0;
    }
    if (u > (int32_t)DC_POS_MAX) {
        return DC_POS_MAX;
    }
    return (uint16_t)u;
}

uint8_t fw_state_bits(const FW_DATA fw_joint *j)
{
    uint8_t e = 0;
    if (!j->enabled) {
        e |= DC_ERR_DISABLED;
    }
    if (j->following) {
        e |= DC_ERR_FOLLOWING;
    }
    return e;
}

static void fw_motor_off(FW_DATA fw_joint *j)
{
    j->enabled = 0;
    j->duty = 0;
    j->out = 0;
    j->bridge = FW_BRIDGE_STOP;
    j->v_q8 = 0;
    j->a_q8 = 0;
    j->i_q16 = 0;
}

static void fw_send_status(FW_DATA fw_joint *j, uint8_t err, uint8_t with_pos)
{
    uint8_t b[8];
    uint8_t n;
    n = dc_encode_status(b, j->cfg.id, (uint8_t)(err | fw_state_bits(j)), with_pos, fw_position(j));
    (void)fw_ring_write(&j->tx, b, n);
}

/* Range checks of a WRITE's parameters; returns the error bits (0 = executable). */
static uint8_t fw_check_write(const FW_DATA fw_joint *j, uint8_t en, uint8_t speed, uint16_t pos)
{
    uint8_t err = 0;
    /* EN has no bit of its own in the ERR byte; a value other than 0/1 is reported as a range error. */
    if (en > 1u || pos > DC_POS_MAX || pos < j->cfg.pos_min || pos > j->cfg.pos_max) {
        err |= DC_ERR_POSITION;
    }
    if (speed > DC_SPEED_MAX) {
        err |= DC_ERR_SPEED;
    }
    return err;
}

static void fw_exec_write(FW_DATA fw_joint *j, uint8_t en, uint8_t speed, uint16_t pos)
{
    if (en == 0u) {
        fw_motor_off(j);
        return;
    }
    if (!j->enabled) {
        /* Bumpless start: the setpoint starts where the joint is. */
        j->sp_q8 = FW_Q8(j->counts);
        j->v_q8 = 0;
        j->i_q16 = 0;
    }
    j->enabled = 1;
    j->following = 0;
    j->at_goal = 0;
    if (speed == 0u) {
        /* SPEED 0 = hold: stop the setpoint where it is. */
        j->goal = j->sp_q8 >> 8;
        j->sp_q8 = FW_Q8(j->goal);
        j->goal_q8 = j->sp_q8;
        j->v_q8 = 0;
        j->vmax_q8 = 0;
    } else {
        j->goal = fw_units_to_counts(j, pos);
        j->goal_q8 = FW_Q8(j->goal);
        j->vmax_q8 = j->vstep_q8 * (int32_t)(int16_t)speed; /* speed / 127 of full speed, no division */
    }
}

static void fw_arm_start_next(FW_DATA fw_joint *j);

/* Send this controller's reply if its slot has come. Its own reply ends its slot here: the
 * controller does not hear itself, and the bytes are queued in order behind anything sent before. */
static void fw_arm_maybe_send(FW_DATA fw_joint *j)
{
    FW_DATA fw_arm_sched *a = &j->arm;
    if (a->running && a->active && a->cur == a->mine) {
        fw_send_status(j, a->err, 1);
        a->active = 0;
        a->cur = (uint8_t)(a->cur + 1u);
        a->begun = 0;
        a->deadline = (uint16_t)(j->now + j->cfg.slot_ticks + 1u);
        if (a->cur == a->count) {
            fw_arm_start_next(j);
        }
    }
}

/* The current slot is over (its reply was heard, or it timed out): on to the next one; after the
 * last one the queued packet, if any, starts its schedule. */
static void fw_arm_advance(FW_DATA fw_joint *j)
{
    FW_DATA fw_arm_sched *a = &j->arm;
    a->cur = (uint8_t)(a->cur + 1u);
    a->begun = 0;
    a->deadline = (uint16_t)(j->now + j->cfg.slot_ticks + 1u);
    if (a->cur >= a->count) {
        fw_arm_start_next(j);
    } else {
        fw_arm_maybe_send(j);
    }
}

/* Execute this controller's entry {JID INSTR EN SPEED POS_L POS_H} of an arm packet; returns the
 * error bits of its reply. */
static uint8_t fw_arm_entry(FW_DATA fw_joint *j, const FW_DATA uint8_t *e)
{
    uint8_t err = 0;
    if (e[1] == DC_INSTR_WRITE) {
        uint16_t pos = (uint16_t)(e[4] | ((uint16_t)e[5] << 8));
        err = fw_check_write(j, e[2], e[3], pos);
        if (err == 0u) {
            fw_exec_write(j, e[2], e[3], pos);
        }
    } else if (e[1] != DC_INSTR_READ) {
        err = DC_ERR_INSTRUCTION;
    }
    j->rx_frames++;
    return err;
}

/* Fill a schedule from a verified arm packet; executes this controller's entry (a WRITE takes
 * effect when the packet arrives; the reply, in its slot, reports the position then). */
static void fw_arm_load(FW_DATA fw_joint *j, FW_DATA fw_arm_sched *a, const FW_DATA uint8_t *b)
{
    uint8_t n = b[2];
    uint8_t id = j->cfg.id;
    uint8_t k;
    uint8_t o = 3; /* offset of entry k: 3 + 6 k, kept by addition (SDCC multiplies by library call) */
    a->active = 0;
    for (k = 0; k < n; ++k, o = (uint8_t)(o + 6u)) {
        uint8_t jid = b[o];
        a->order[k] = jid;
        if (jid == id) {
            a->active = 1;
            a->mine = k;
            a->err = fw_arm_entry(j, b + o);
        }
    }
    a->count = n;
    a->cur = 0;
    a->begun = 0;
    a->running = 1;
}

/* The running schedule has ended: take up the queued packet's (field by field: SDCC's pic16
 * port turns a struct assignment into an undeclared __memcpy). */
static void fw_arm_start_next(FW_DATA fw_joint *j)
{
    FW_DATA fw_arm_sched *a = &j->arm;
    FW_DATA fw_arm_sched *q = &j->arm_next;
    uint8_t k;
    a->running = q->running;
    if (!q->running) {
        a->active = 0;
        return;
    }
    a->active = q->active;
    a->count = q->count;
    a->mine = q->mine;
    a->err = q->err;
    for (k = 0; k < q->count; ++k) {
        a->order[k] = q->order[k];
    }
    q->running = 0;
    q->active = 0;
    a->cur = 0;
    a->begun = 0;
    a->deadline = (uint16_t)(j->now + j->cfg.slot_ticks + 1u);
    fw_arm_maybe_send(j); /* the first named controller replies at once */
}

static void fw_handle_arm(FW_DATA fw_joint *j, const FW_DATA uint8_t *b)
{
    if (j->arm.running) {
        /* Slots of the previous packet are still to come: this one waits for them to end. Only
         * one packet waits; a later one replaces it (the host broke the protocol twice). */
        if (j->arm_next.running && j->arm_dropped != 0xFFu) {
            j->arm_dropped++;
        }
        fw_arm_load(j, &j->arm_next, b);
        return;
    }
    fw_arm_load(j, &j->arm, b);
    j->arm.deadline = (uint16_t)(j->now + j->cfg.slot_ticks + 1u);
    fw_arm_maybe_send(j); /* the first named controller replies at once */
}

static void fw_handle_joint(FW_DATA fw_joint *j, const FW_DATA uint8_t *b, uint8_t checksum_ok)
{
    uint8_t id = b[2];
    uint8_t len = b[3];
    uint8_t instr = b[4];
    uint8_t err = 0;
    uint8_t broadcast = id == DC_ID_BROADCAST;

    if (j->arm.running && id == j->arm.order[j->arm.cur] && id != j->cfg.id) {
        /* The reply of the controller whose slot it is: the next one may speak now. */
        if (checksum_ok) {
            fw_arm_advance(j);
        }
        return;
    }
    if (id != j->cfg.id && !broadcast) {
        return; /* another controller's request or reply */
    }
    if (!broadcast) {
        /* A request to this controller ends the arm replies it still owes (it answers this one
         * instead); the schedules themselves keep running, so its slot there times out. */
        j->arm.active = 0;
        j->arm_next.active = 0;
    }
    if (!checksum_ok) {
        if (!broadcast) {
            fw_send_status(j, DC_ERR_CHECKSUM, 0);
        }
        return;
    }
    if (instr == DC_INSTR_WRITE) {
        if (len != 6u) {
            err = DC_ERR_LENGTH;
        } else {
            err = fw_check_write(j, b[5], b[6], (uint16_t)(b[7] | ((uint16_t)b[8] << 8)));
            if (err == 0u) {
                fw_exec_write(j, b[5], b[6], (uint16_t)(b[7] | ((uint16_t)b[8] << 8)));
                j->rx_frames++;
            }
        }
        if (!broadcast) {
            fw_send_status(j, err, 0);
        }
    } else if (instr == DC_INSTR_READ) {
        if (len != 2u) {
            err = DC_ERR_LENGTH;
        } else {
            j->rx_frames++;
        }
        if (!broadcast) {
            fw_send_status(j, err, (uint8_t)(err == 0u));
        }
    } else if (!broadcast) {
        fw_send_status(j, DC_ERR_INSTRUCTION, 0);
    }
}

void fw_uart_rx_activity(FW_DATA fw_joint *j)
{
    if (j->arm.running) {
        /* A byte on the bus: the current slot is in use (extended while bytes arrive). */
        j->arm.begun = 1;
        j->arm.deadline = (uint16_t)(j->now + j->cfg.slot_ticks + 1u);
    }
}

uint8_t fw_uart_rx_wants_others(const FW_DATA fw_joint *j)
{
    /* fw_handle_joint's first test is the only use of another controller's frame. */
    return j->arm.running;
}

void fw_uart_rx_frame(FW_DATA fw_joint *j, const FW_DATA dc_frame *f)
{
    if (f->kind == DC_FRAME_ARM) {
        /* ARM 1 = IDs 1-6, ARM 2 = IDs 7-12: the finder already checked the JIDs against ARM. */
        fw_handle_arm(j, f->bytes);
    } else {
        fw_handle_joint(j, f->bytes, f->checksum_ok);
    }
}

void fw_uart_rx_byte(FW_DATA fw_joint *j, uint8_t byte)
{
    dc_frame f;
    fw_uart_rx_activity(j);
    if (dc_parser_push(&j->parser, byte, &f)) {
        fw_uart_rx_frame(j, &f);
    }
}

static void fw_count(FW_DATA fw_joint *j, uint16_t cw, uint16_t ccw)
{
    /* Differences of 16-bit counters are right modulo 2^16 as long as fewer than 65536 pulses
     * arrive between two ticks (290 per ms at the fastest: the wrist, 8,500 rpm x 2,048 / 60,000). */
    uint16_t dcw = (uint16_t)(cw - j->last_cw);
    uint16_t dccw = (uint16_t)(ccw - j->last_ccw);
    int16_t d16;
    int32_t d;
    int32_t cpr;
    if (cw < j->last_cw) {
        j->cw_wraps++;
    }
    if (ccw < j->last_ccw) {
        j->ccw_wraps++;
    }
    j->last_cw = cw;
    j->last_ccw = ccw;
    /* Net motion in 16 bits first: valid while it stays below 32,768 counts per tick (113 times the
     * fastest motor's 290). Also sidesteps an SDCC 4.2 pic16 register-allocation bug: it miscompiles
     * (int32_t)u16 - (int32_t)u16 (the upper bytes reuse the result's low registers). */
    d16 = (int16_t)(uint16_t)(dcw - dccw);
    d = d16;
    if (d == 0) {
        return;
    }
    j->counts += d;
    /* Position in 0.5 deg units by remainder bookkeeping: a few subtractions per tick instead of a
     * 32-bit division (about 1,600 cycles with SDCC's library on the PIC18). */
    cpr = (int32_t)j->counts_per_rev;
    {
        /* d * 720 by shifts (720 = 512 + 128 + 64 + 16), modulo 2^32 like the product: SDCC's
         * 32-bit multiply is a library call of several hundred cycles, in every tick. */
        uint32_t ud = (uint32_t)d;
        j->pos_r += (int32_t)((ud << 9) + (ud << 7) + (ud << 6) + (ud << 4));
    }
    while (j->pos_r >= cpr) {
        j->pos_r -= cpr;
        j->pos_q++;
    }
    while (j->pos_r < 0) {
        j->pos_r += cpr;
        j->pos_q--;
    }
}

/* The reply slots of the running arm schedule (called while j->arm.running). */
static void fw_slots(FW_DATA fw_joint *j)
{
    if (j->arm.active && j->arm.cur == j->arm.mine) {
        return;
    }
    if ((int16_t)(j->now - j->arm.deadline) >= 0) {
        /* The expected controller did not finish (or begin) in its slot: skip it. */
        fw_arm_advance(j);
    }
}

/* A macro, not a function: 32-bit arguments are costly to pass on the PIC18. */
#define FW_ABS(v) ((v) < 0 ? -(v) : (v))

/* The position loop, once per tick. Each field of j it uses is read into a local once and
 * written back once: SDCC's pic16 port recomputes a field's address through the pointer at every
 * access (18 cycles for an int32_t, against 8 for a local). */
static void fw_control(FW_DATA fw_joint *j)
{
    int32_t goal_q8;
    int32_t sp;   /* setpoint [counts, Q8] */
    int32_t v;    /* setpoint velocity [counts per tick, Q8] */
    int32_t vdes; /* this tick's setpoint velocity [counts per tick, Q8] */
    int32_t vmax;
    int32_t dist; /* goal - setpoint [counts, Q8] */
    int32_t mag;  /* |dist| */
    int32_t e;    /* position error [counts] */
    int32_t ae;   /* |e| */
    int32_t u;
    int32_t p;
    int32_t x;
    int32_t ic;   /* integral [duty, Q16] */
    uint32_t ff;
    int16_t e16;
    uint16_t kp16;
    uint8_t want;

    if (!j->enabled) {
        fw_motor_off(j);
        return;
    }
    /* Trajectory: move the setpoint toward the goal no faster than the commanded speed. */
    goal_q8 = j->goal_q8;
    sp = j->sp_q8;
    v = j->v_q8;
    vmax = j->vmax_q8;
    dist = goal_q8 - sp;
    mag = FW_ABS(dist);
    vdes = mag >> FW_APPROACH_SHIFT;
    if (vdes < 256) {
        vdes = 256; /* at least one count per tick, so the setpoint lands on the goal */
    }
    if (vdes > vmax) {
        vdes = vmax;
    }
    if (dist < 0) {
        vdes = -vdes;
    }
    if (vdes > v + j->acc_q8) {
        vdes = v + j->acc_q8;
    } else if (vdes < v - j->acc_q8) {
        vdes = v - j->acc_q8;
    }
    if (mag <= FW_ABS(vdes) || vmax == 0) {
        sp = goal_q8; /* lands: the velocity drops to 0 in this tick */
        j->a_q8 = -vdes;
        v = 0;
    } else {
        sp += vdes;
        j->a_q8 = vdes - v;
        v = vdes;
    }
    j->sp_q8 = sp;
    j->v_q8 = v;

    /* Protection: following error, and a joint that left its limits. */
    x = j->counts;
    e = (sp >> 8) - x;
    ae = FW_ABS(e);
    if (ae > j->follow_counts || x < j->trip_lo || x > j->trip_hi) {
        fw_motor_off(j);
        j->following = 1;
        return;
    }

    /* At the goal and inside the deadband: bridge in its stop state. */
    if (sp == goal_q8 && ae <= j->deadband) {
        j->at_goal = 1;
        j->duty = 0;
        j->out = 0;
        j->bridge = FW_BRIDGE_STOP;
        return;
    }
    j->at_goal = 0;

    /* Velocity feed-forward + PI on the position error; duty in 1/1024 of full voltage. |e| <=
     * 32767 after the clamp and 0 <= kp_q16 <= 65535 (fw_init): e * kp_q16 exactly, by 8x8
     * products (fw_mul.h), |p| < 2^31. */
    if (e > FW_E_CLAMP) {
        e = FW_E_CLAMP;
    } else if (e < -FW_E_CLAMP) {
        e = -FW_E_CLAMP;
    }
    e16 = (int16_t)e;
    kp16 = (uint16_t)j->kp_q16;
    FW_MUL_S16_U16(p, e16, kp16);
    /* The feed-forward with the 8 ms lead: x = v + 8 a [counts per tick, Q8] (a * 8 as a shift,
     * modulo 2^32 like the product), duty = x * ff_q16 / 2^16. FW_MUL_S32_U32 gives the bits of
     * the 32-bit product whatever the factors; it takes its 8x8 path when one of them is below
     * 2^16, and one always is: ff_q16 = 1023 x 65536 / full_q8 < 2^16 unless full_q8 < 1024
     * (under 4 counts per tick at full speed), and |x| <= 8 (full_q8 + 63), under 8,700 then:
     * |v_q8| <= 127 x vstep_q8 <= full_q8 + 63 (each setpoint velocity is at most a commanded
     * vmax_q8, or a step of acc_q8 = full_q8 / 16 from the last one towards it), and |a_q8| <=
     * acc_q8 except in the landing tick (v = 0, a = -v). |x ff_q16| <= 8 x 1.25 x 1023 x 65536 <
     * 2^30: no overflow. */
    x = v + (int32_t)((uint32_t)j->a_q8 << FW_TAU_SHIFT);
    ff = (uint32_t)j->ff_q16;
    FW_MUL_S32_U32(x, x, ff);
    ic = j->i_q16;
    u = (x >> 16) + (p >> 16) + (ic >> 16);
    if (u > 1023L) {
        u = 1023L;
    } else if (u < -1023L) {
        u = -1023L;
    } else {
        /* Integrate only while the output is not saturated (anti-windup). */
        ic += p >> FW_KI_SHIFT;
        if (ic > (512L << 16)) {
            ic = 512L << 16;
        } else if (ic < -(512L << 16)) {
            ic = -(512L << 16);
        }
        j->i_q16 = ic;
    }
    want = u > 0 ? FW_BRIDGE_CW : (u < 0 ? FW_BRIDGE_CCW : FW_BRIDGE_STOP);
    if ((want == FW_BRIDGE_CW && j->bridge == FW_BRIDGE_CCW) || (want == FW_BRIDGE_CCW && j->bridge == FW_BRIDGE_CW)) {
        /* Reversal: one tick in the stop state so the two bridge halves never conduct together. */
        want = FW_BRIDGE_STOP;
        u = 0;
    }
    j->bridge = want;
    j->out = (int16_t)u;
    j->duty = (uint16_t)(u < 0 ? -u : u);
}

void fw_control_tick(FW_DATA fw_joint *j, uint16_t cw_count, uint16_t ccw_count)
{
    j->now = (uint16_t)(j->now + 1u);
    /* Each call only when it has work: a call costs SDCC 50-130 cycles before its first test. */
    if (cw_count != j->last_cw || ccw_count != j->last_ccw) {
        fw_count(j, cw_count, ccw_count);
    }
    if (j->arm.running) {
        fw_slots(j);
    }
    fw_control(j);
}
