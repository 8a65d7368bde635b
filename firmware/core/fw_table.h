/* Drive-train constants of the DC-Robot Arm's joint controllers (thesis Table 2.3), by ID. */
#ifndef ARMKIT_FW_TABLE_H
#define ARMKIT_FW_TABLE_H

#include "fw_joint.h"

#ifdef __cplusplus
extern "C" {
#endif

/** fw_config_default with the gear ratio, encoder CPR and motor no-load rpm of controller `id`
 * (1 shoulder pitch, 2 shoulder roll, 3 shoulder rotation, 4 elbow, 5 wrist, 6 gripper; 7-12 the
 * same joints of the left arm). Returns 0 for an ID outside 1..12. */
uint8_t fw_config_for_id(FW_DATA fw_config *c, uint8_t id);

#ifdef __cplusplus
}
#endif

#endif
