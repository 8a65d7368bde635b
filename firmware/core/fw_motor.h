/* Host-side model of one DC joint's drive train for the simulator and the host tests: a Faulhaber
 * DC motor driven through the H-bridge, its gearhead, a quadrature encoder and the decoder board
 * of thesis 4.1 that turns every A/B edge into a CW or CCW pulse counted by two 16-bit counters.
 * Uses double and <math.h>: linked into the host library only, never into the chip image.
 *
 * Motor: a first-order speed response  tau * dw/dt = u * w0 - w - w0 * T_load / T_stall,
 * with u = duty/1024 signed by the bridge (CW +, CCW -, stop = 0: the bridge shorts the motor,
 * which brakes it with the same time constant), w0 the no-load speed and T_stall the motor torque
 * the model takes as the stall torque. Integrated exactly for each step (piecewise-constant input).
 * Encoder: x4 edges = floor(motor angle / 2pi * cpr * 4); each edge forward adds one to the CW
 * counter, each edge backward one to the CCW counter (uint16_t, wrapping like the PIC's timers). */
#ifndef ARMKIT_FW_MOTOR_H
#define ARMKIT_FW_MOTOR_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double no_load_rpm;     /* motor no-load speed at full voltage [rpm] */
    double stall_torque_mnm;/* motor torque taken as stall torque [mNm] (Table 2.3's figure) */
    double gear_ratio;      /* motor turns per joint turn */
    int encoder_cpr;        /* encoder cycles per motor turn */
    double time_constant_s; /* mechanical time constant with the reflected load [s]; default 0.010 */
} fw_motor_params;

typedef struct {
    fw_motor_params p;
    double motor_rad;        /* motor shaft angle from the start [rad] */
    double motor_rad_s;      /* motor speed [rad/s] */
    double load_mnm;         /* external load torque at the motor shaft [mNm], + opposes CW */
    int locked;              /* 1: the joint is blocked (an obstacle, a mechanical stop): no motion */
    int64_t edges;           /* net x4 edges from the start (= floor of the encoder phase) */
    uint16_t cw;             /* CW pulse counter */
    uint16_t ccw;            /* CCW pulse counter */
    uint64_t edge_total;     /* all edges either way (for edge-rate statistics) */
} fw_motor;

/** Parameters with the 10 ms default time constant. */
void fw_motor_params_init(fw_motor_params *p, double no_load_rpm, double stall_torque_mnm, double gear_ratio,
                          int encoder_cpr);
/** At rest at joint angle `joint_deg` relative to where the counters were zero; counters start at
 * cw0/ccw0 (any value: the firmware only uses differences). */
void fw_motor_init(fw_motor *m, const fw_motor_params *p, double joint_deg, uint16_t cw0, uint16_t ccw0);
/** Advance dt_s seconds with the given duty (0..1023 of 1024) and bridge pins (FW_BRIDGE_*;
 * anything but CW or CCW drives 0 V, i.e. brakes). */
void fw_motor_step(fw_motor *m, double dt_s, uint16_t duty, uint8_t bridge);
/** Joint angle [deg] from the motor angle through the gearhead. */
double fw_motor_joint_deg(const fw_motor *m);
/** Joint speed [deg/s]. */
double fw_motor_joint_deg_s(const fw_motor *m);

#ifdef __cplusplus
}
#endif

#endif
