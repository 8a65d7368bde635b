/* PIC18F4520 joint controller: configuration bits and the main loop. */
#include "../../core/fw_app.h"

#pragma config OSC = HS, FCMEN = OFF, IESO = OFF, PWRT = ON, BOREN = OFF, WDT = OFF
#pragma config MCLRE = ON, PBADEN = OFF, LVP = OFF, XINST = OFF, DEBUG = OFF

/* The controller state: the only instance on this chip (the core itself has no globals). */
static fw_joint joint;

void main(void)
{
    (void)fw_app_init(&joint);
    for (;;) {
        fw_app_poll(&joint);
    }
}
