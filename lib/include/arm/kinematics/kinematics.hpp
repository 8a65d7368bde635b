// Part `kinematics`: the math of an arm.
//
// What it is: forward kinematics (fk.hpp), the closed-form inverse (ik.hpp), the links'
// clearance from the platform's obstacles (collision.hpp), and the fits that calibrate an arm
// (calibration_fit.hpp); any serial chain's FK and Jacobian (chain.hpp), its numeric inverse
// (numeric_ik.hpp) and its DH rows from where its axes lie (chain_from_axes.hpp). Pure functions
// over a constant model.
//
// What it may include: base, model. The math knows no I/O: no file, stream or port header.
#pragma once

#include "arm/kinematics/calibration_fit.hpp"
#include "arm/kinematics/chain.hpp"
#include "arm/kinematics/chain_from_axes.hpp"
#include "arm/kinematics/collision.hpp"
#include "arm/kinematics/fk.hpp"
#include "arm/kinematics/ik.hpp"
#include "arm/kinematics/numeric_ik.hpp"
