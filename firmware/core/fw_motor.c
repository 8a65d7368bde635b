#include "fw_motor.h"

#include <math.h>

#include "fw_joint.h"

#define FW_PI 3.14159265358979323846

void fw_motor_params_init(fw_motor_params *p, double no_load_rpm, double stall_torque_mnm, double gear_ratio,
                          int encoder_cpr)
{
    p->no_load_rpm = no_load_rpm;
    p->stall_torque_mnm = stall_torque_mnm;
    p->gear_ratio = gear_ratio;
    p->encoder_cpr = encoder_cpr;
    p->time_constant_s = 0.010;
}

void fw_motor_init(fw_motor *m, const fw_motor_params *p, double joint_deg, uint16_t cw0, uint16_t ccw0)
{
    m->p = *p;
    m->motor_rad = joint_deg * FW_PI / 180.0 * p->gear_ratio;
    m->motor_rad_s = 0.0;
    m->load_mnm = 0.0;
    m->locked = 0;
    m->edges = (int64_t)floor(m->motor_rad / (2.0 * FW_PI) * p->encoder_cpr * 4.0);
    m->cw = cw0;
    m->ccw = ccw0;
    m->edge_total = 0;
}

void fw_motor_step(fw_motor *m, double dt_s, uint16_t duty, uint8_t bridge)
{
    double w0 = m->p.no_load_rpm * 2.0 * FW_PI / 60.0; /* [rad/s] */
    double u = 0.0;
    double w_inf;
    double decay;
    double tau = m->p.time_constant_s;
    int64_t e;
    if (m->locked) {
        m->motor_rad_s = 0.0;
        return;
    }
    if (bridge == FW_BRIDGE_CW) {
        u = (double)duty / 1024.0;
    } else if (bridge == FW_BRIDGE_CCW) {
        u = -(double)duty / 1024.0;
    }
    w_inf = u * w0;
    if (m->p.stall_torque_mnm > 0.0) {
        w_inf -= w0 * m->load_mnm / m->p.stall_torque_mnm;
    }
    /* Exact solution of the first-order response over the step: w -> w_inf with time constant tau. */
    decay = tau > 0.0 ? exp(-dt_s / tau) : 0.0;
    m->motor_rad += w_inf * dt_s + (m->motor_rad_s - w_inf) * tau * (1.0 - decay);
    m->motor_rad_s = w_inf + (m->motor_rad_s - w_inf) * decay;
    e = (int64_t)floor(m->motor_rad / (2.0 * FW_PI) * m->p.encoder_cpr * 4.0);
    if (e > m->edges) {
        m->cw = (uint16_t)(m->cw + (uint16_t)(uint64_t)(e - m->edges));
        m->edge_total += (uint64_t)(e - m->edges);
    } else if (e < m->edges) {
        m->ccw = (uint16_t)(m->ccw + (uint16_t)(uint64_t)(m->edges - e));
        m->edge_total += (uint64_t)(m->edges - e);
    }
    m->edges = e;
}

double fw_motor_joint_deg(const fw_motor *m)
{
    return m->motor_rad / m->p.gear_ratio * 180.0 / FW_PI;
}

double fw_motor_joint_deg_s(const fw_motor *m)
{
    return m->motor_rad_s / m->p.gear_ratio * 180.0 / FW_PI;
}
