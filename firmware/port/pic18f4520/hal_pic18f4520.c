/* hal.h for the PIC18F4520 at 20 MHz (HS crystal, 5 MIPS). The only file with registers.
 *
 * Pins: RC6/TX, RC7/RX EUSART; RC5 bus driver enable; RC2/CCP1 PWM; RC0/T13CKI CW pulses
 * (Timer1); RA4/T0CKI CCW pulses (Timer0); RD0..RD3 bridge A..D. Timer3 + CCP2 special event
 * make the 1 kHz tick; Timer2 is the PWM time base. Register names come from the declarations
 * scripts/pic-toolchain generates from gputils' p18f4520.inc (no bitfield structs: masks). */
#include "../../hal.h"

#include "p18f4520_sfr.h"

#ifndef FW_JOINT_ID
#error "FW_JOINT_ID (1..12) must be defined by the build"
#endif

/* Bit masks (PIC18F4520 datasheet register maps). */
#define PIR1_RCIF 0x20u
#define PIR1_TXIF 0x10u
#define PIE1_RCIE 0x20u
#define PIR2_CCP2IF 0x01u
#define RCSTA_SPEN 0x80u
#define RCSTA_CREN 0x10u
#define RCSTA_FERR 0x04u
#define RCSTA_OERR 0x02u
#define TXSTA_TXEN 0x20u
#define TXSTA_BRGH 0x04u
#define TXSTA_TRMT 0x02u
#define BAUDCON_BRG16 0x08u
#define INTCON_GIE 0x80u
#define INTCON_PEIE 0x40u
#define DE_PIN 0x20u /* RC5 */

/* The RX ring lives here, not in the core: the ISR must not share non-reentrant functions with
 * the main loop, so it writes the ring inline. Power-of-two size, one slot kept free. */
#define RX_SIZE 64u /* a 40-byte arm packet plus the backlog of parsing it during ticks */
#define RX_MASK (RX_SIZE - 1u)
static volatile uint8_t rx_buf[RX_SIZE];
static volatile uint8_t rx_head; /* written by the ISR only */
static volatile uint8_t rx_tail; /* written by the main loop only */
static volatile uint8_t rx_overruns;

void high_isr(void) __interrupt(1)
{
    /* One source: a received byte. ~40 instruction cycles with SDCC's context save (measured in
     * gpsim, docs/firmware.md), against 434 cycles per byte at 115200 baud. */
    while (PIR1 & PIR1_RCIF) {
        uint8_t b;
        uint8_t next;
        if (RCSTA & RCSTA_OERR) {
            RCSTA &= (uint8_t)~RCSTA_CREN; /* clear the overrun, as the datasheet prescribes */
            RCSTA |= RCSTA_CREN;
            rx_overruns++;
        }
        b = RCREG;
        next = (uint8_t)((rx_head + 1u) & RX_MASK);
        if (next != rx_tail) {
            rx_buf[rx_head] = b;
            rx_head = next;
        } else {
            rx_overruns++;
        }
    }
}

void hal_init(void)
{
    ADCON1 = 0x0F;            /* all of PORTA/B/E digital */
    LATD = 0x0A;              /* bridge stop state (A=0 B=1 C=0 D=1) before the pins become outputs */
    TRISD = 0xF0;             /* RD0..RD3 outputs */
    LATC = 0x00;
    TRISC = 0xC1 | 0x02;      /* RC7/RX and RC6/TX inputs (EUSART owns them), RC0 T13CKI in, RC1 unused in */
    TRISA = 0xFF;             /* RA4/T0CKI input */

    /* EUSART 115200 8N1: BRG16 = 1, BRGH = 1, SPBRG = 42 -> 20 MHz / (4 * 43) = 116,279 baud (+0.9 %). */
    BAUDCON = BAUDCON_BRG16;
    SPBRGH = 0;
    SPBRG = 42;
    TXSTA = TXSTA_TXEN | TXSTA_BRGH;
    RCSTA = RCSTA_SPEN | RCSTA_CREN;

    /* PWM: Timer2 1:1, PR2 = 255 -> 20 MHz / (4 * 256) = 19.53 kHz with the full 10 bits (eq. 4.2). */
    PR2 = 255;
    CCPR1L = 0;
    CCP1CON = 0x0C;           /* PWM mode, duty LSBs 0 */
    T2CON = 0x04;             /* TMR2ON, prescale 1:1, postscale 1:1 */

    /* Counters: the decoder board's CW pulses on T13CKI (Timer1), CCW pulses on T0CKI (Timer0),
     * rising edges. (CW is on Timer1 because gpsim 0.31 counts Fosc/4 in Timer0's 16-bit mode
     * whatever T0CS says, so only Timer1's path can be tested there: docs/firmware.md.) */
    T0CON = 0xA8;             /* TMR0ON, 16-bit, T0CKI, rising edge, no prescaler */
    TMR0H = 0;
    TMR0L = 0;
    T1CON = 0x83;             /* RD16, 1:1, oscillator off, synchronised, external clock, TMR1ON */
    TMR1H = 0;
    TMR1L = 0;

    /* Tick: Timer3 at Fosc/4 = 5 MHz, CCP2 compare with special event trigger resets it every
     * 5000 cycles = 1 ms. T3CCP2 = 1: Timer3 is the compare time base of both CCPs (CCP1's PWM
     * uses Timer2 whatever these bits say), so Timer1 stays a pure counter. */
    T3CON = 0xC9;             /* RD16, T3CCP2 (+T3CCP1), 1:1, internal clock, TMR3ON */
    TMR3H = 0;
    TMR3L = 0;
    CCPR2H = (uint8_t)(4999u >> 8);
    CCPR2L = (uint8_t)(4999u & 0xFFu);
    CCP2CON = 0x0B;           /* compare, special event trigger */
    PIR2 &= (uint8_t)~PIR2_CCP2IF;

    rx_head = 0;
    rx_tail = 0;
    rx_overruns = 0;
    PIE1 = PIE1_RCIE;
    INTCON = INTCON_GIE | INTCON_PEIE;
}

uint8_t hal_joint_id(void)
{
    return FW_JOINT_ID;
}

uint8_t hal_uart_rx_count(void)
{
    return (uint8_t)((uint8_t)(rx_head - rx_tail) & RX_MASK);
}

uint8_t hal_uart_rx_pop(void)
{
    uint8_t b = rx_buf[rx_tail];
    rx_tail = (uint8_t)((rx_tail + 1u) & RX_MASK);
    return b;
}

uint8_t hal_uart_tx_ready(void)
{
    return (PIR1 & PIR1_TXIF) ? 1u : 0u;
}

void hal_uart_tx(uint8_t byte)
{
    LATC |= DE_PIN;
    TXREG = byte;
}

void hal_uart_tx_idle(void)
{
    if (TXSTA & TXSTA_TRMT) {
        LATC &= (uint8_t)~DE_PIN;
    }
}

void hal_pwm_set(uint16_t duty)
{
    if (duty > 1023u) {
        duty = 1023u;
    }
    CCPR1L = (uint8_t)(duty >> 2);
    CCP1CON = (uint8_t)(0x0Cu | (uint8_t)((duty & 3u) << 4));
}

void hal_bridge_set(uint8_t pins)
{
    LATD = (uint8_t)((LATD & 0xF0u) | (pins & 0x0Fu));
}

uint16_t hal_counter_cw(void)
{
    uint8_t lo = TMR1L; /* RD16: reading TMR1L latches TMR1H, so the two bytes belong together */
    return (uint16_t)(((uint16_t)TMR1H << 8) | lo);
}

uint16_t hal_counter_ccw(void)
{
    uint8_t lo = TMR0L; /* reading TMR0L latches TMR0H */
    return (uint16_t)(((uint16_t)TMR0H << 8) | lo);
}

uint8_t hal_tick_elapsed(void)
{
    if (PIR2 & PIR2_CCP2IF) {
        PIR2 &= (uint8_t)~PIR2_CCP2IF;
        return 1;
    }
    return 0;
}
