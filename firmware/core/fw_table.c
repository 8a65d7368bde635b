#include "fw_table.h"

/* Table 2.3: 3863H024C 415:1, 3863H024C 246:1, 3863A024C CSD 160:1, 2642W024CR CSD 160:1,
 * 2342S024CR 246:1, 2224U024SR 246:1; HEDS-5500 500 CPR on the first four, IE2-512 on the rest. */
static const uint16_t fw_gear[6] = {415, 246, 160, 160, 246, 246};
static const uint16_t fw_cpr[6] = {500, 500, 500, 500, 512, 512};
static const uint16_t fw_rpm[6] = {6700, 6700, 6700, 6400, 8500, 7800};

uint8_t fw_config_for_id(FW_DATA fw_config *c, uint8_t id)
{
    uint8_t k;
    if (id < 1u || id > 12u) {
        return 0;
    }
    k = (uint8_t)((id - 1u) % 6u);
    fw_config_default(c, id, fw_gear[k], fw_cpr[k], fw_rpm[k]);
    return 1;
}
