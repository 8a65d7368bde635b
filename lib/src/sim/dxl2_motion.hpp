// How a simulated Protocol 2.0 servo's shaft moves: the operating modes and the velocity
// profile of the ROBOTIS e-manual (_includes/en/dxl/control_table_opmode_six_2.md,
// control_table_profile_velocity.md, control_table_moving_status.md), on an unloaded shaft.
// Internal to part `sim`.
#pragma once

#include "arm/base/time.hpp"
#include "sim/dxl2_table.hpp"

namespace arm::sim::dxl2sim {

//! The shaft's state between control steps [ticks, ticks/s], in the frame of Present Position
//! (actual position + Homing Offset).
struct Shaft {
    double position = 0;
    double velocity = 0;
    //! Time-based profile (Drive Mode bit 2): the speed and acceleration worked out when the goal
    //! was written [ticks/s, ticks/s^2]; unused by the velocity-based profile.
    double timed_speed = 0, timed_accel = 0;
    bool profile_ongoing = false;
};

//! Drive Mode bit 2: Profile Velocity and Acceleration are times [ms], not a speed and an
//! acceleration (_includes/en/dxl/control_table_drivemode.md).
inline constexpr int kTimeBasedProfileBit = 0x04;

//! The servo's reaction to a new goal position in a time-based profile: the speed and
//! acceleration that cover the distance in Profile Velocity's time with Profile
//! Acceleration's ramps (at most half of it, as the e-manual says).
void plan_timed_profile(const ControlTable& table, Shaft& shaft);
//! Runs the shaft `dt` seconds forward in the table's operating mode (torque off: it stays
//! where it is), and writes the present values (position, velocity, PWM, current, moving,
//! moving status, the profile's trajectory) into the table.
void step_shaft(ControlTable& table, Shaft& shaft, double dt);
//! Writes the present values of a shaft that has not moved (at power-on, after REBOOT).
void publish_shaft(ControlTable& table, const Shaft& shaft);
//! Raw position ticks in one turn of the shaft (the model's position_span_ticks; 4,096 on the
//! X series when a file lacks it).
double ticks_per_rev(const ControlTable& table);
//! The operating mode bounds goal_position by the position limits now (position mode).
bool position_limits_apply(const ControlTable& table);

}  // namespace arm::sim::dxl2sim
