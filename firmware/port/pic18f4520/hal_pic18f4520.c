/* hal.h for the PIC18F4520 at 20 MHz (HS crystal, 5 MIPS). The only file with registers.
 *
 * Pins: RC6/TX, RC7/RX EUSART; RC5 bus driver enable; RC2/CCP1 PWM; RC0/T13CKI CW pulses
 * (Timer1); RA4/T0CKI CCW pulses (Timer0, 8-bit + carry); RD0..RD3 bridge A..D. Timer3 runs
 * free as the 1 kHz tick's time base; Timer2 is the PWM time base and paces the DE release. Register names come from the declarations
 * scripts/pic-toolchain generates from gputils' p18f4520.inc (no bitfield structs: masks). */
#include "../../hal.h"

#include "p18f4520_sfr.h"

#ifndef FW_JOINT_ID
#error "FW_JOINT_ID (1..12) must be defined by the build"
#endif

/* Bit masks (PIC18F4520 datasheet register maps). */
#define PIR1_RCIF 0x20u
#define PIR1_TXIF 0x10u
#define PIR1_TMR2IF 0x02u
#define PIE1_RCIE 0x20u
#define PIE1_TXIE 0x10u
#define PIE1_TMR2IE 0x02u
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
#define INTCON_TMR0IE 0x20u
#define INTCON_TMR0IF 0x04u
#define DE_PIN 0x20u /* RC5 */

/* Timer3 runs free at Fosc/4 / 8 = 625 kHz: 625 counts per 1 ms tick, and it wraps after
 * 104.9 ms, so hal_ticks_elapsed counts exactly while the loop calls it at least every 52 ms
 * (half the wrap, the unsigned-difference test); the watchdog (32 ms) resets a loop slower than that. */
#define TICK_T3_COUNTS 625u

/* Received bytes are framed in the ISR (the core's step, dc_step_body.h, on this static parser:
 * direct addressing, no call per byte) and only complete frames are queued for the main loop, as
 * [length][checksum_ok][bytes]. 256 bytes hold 32 READ requests or 6 arm packets of 6 joints:
 * the backlog while the main loop works through frames addressed to this controller. The ISR
 * calls core parser functions only on a frame's completion or a rescan; the main loop calls
 * none of them (no non-reentrant function is shared). Each index is a single byte written by
 * one side only. */
#define FQ_SIZE 256u
#define FQ_MASK 0xFFu /* 256 bytes: the mask is a no-op, the indices wrap by themselves */
#define TX_MASK (FW_RING_SIZE - 1u) /* the core's ring, attached by hal_uart_tx_attach */
static dc_parser rx_parser;       /* the ISR's only */
static dc_frame rx_frame;         /* the ISR's only */
static volatile uint8_t fq[FQ_SIZE];
static volatile uint8_t fq_head;  /* written by the ISR only */
static volatile uint8_t fq_tail;  /* written by the main loop only */
static volatile uint8_t rx_seen;  /* set by the ISR per byte, cleared by the main loop */
static uint8_t de_trmt_seen;      /* the ISR's only: TRMT was set at the last Timer2 period */
/* The ISR's only: 1 while the candidate rx_parser.buf[0..n-1] is also in fq after the header
 * slot at fq_head, byte for byte as it streamed in. A frame found so (every frame of well-formed
 * traffic) is queued by writing its header: copying 40 bytes in the ISR would outlast the
 * EUSART's FIFO. Frames found by a rescan are copied. */
static uint8_t fq_mirror;
/* Frames addressed to other controllers are dropped by the ISR, unqueued, unless the core wants
 * them (rx_listen, hal_uart_rx_listen) or an arm packet it has not yet been handed may make it
 * want them: the arm frames queued and done so far, each counted by one side (wrapping). */
static volatile uint8_t rx_listen;    /* written by the main loop only */
static volatile uint8_t fq_arms_in;   /* written by the ISR only */
static volatile uint8_t fq_arms_out;  /* written by the main loop only */
static FW_DATA fw_ring *tx_ring; /* head written by the core (main loop), tail by the ISR only */
/* Diagnostics, global so the gpsim tests find them by name: EUSART overruns recovered (OERR),
 * frames lost to a full frame queue; each saturates at 255. */
volatile uint8_t hal_rx_overruns;
volatile uint8_t hal_rx_frames_lost;
/* Most bytes the frame queue has held (its high-water mark, headers included), noted by the ISR
 * as it queues a frame; a test may reset it to watch it over a stretch of traffic. */
volatile uint8_t hal_fq_high;
#define FQ_NOTE_HIGH()                                                \
    do {                                                              \
        uint8_t used_ = (uint8_t)(fq_head - fq_tail);                 \
        if (used_ > hal_fq_high) {                                    \
            hal_fq_high = used_;                                      \
        }                                                             \
    } while (0)
static volatile uint8_t ccw_high; /* high byte of the CCW count: Timer0 overflows (8-bit mode) */
static uint16_t tick_next;        /* Timer3 value at which the next tick is due */

/* Queue the frame the parser just completed whose bytes fq already holds after fq_head. */
static void fq_commit(void)
{
    uint8_t h = fq_head;
    fq[h] = rx_frame.length;
    fq[(uint8_t)((h + 1u) & FQ_MASK)] = rx_frame.checksum_ok;
    fq_head = (uint8_t)((uint8_t)(h + 2u + rx_frame.length) & FQ_MASK); /* last: the frame is whole */
    FQ_NOTE_HIGH();
}

/* Queue the frame the parser just completed by copying it (after a rescan). */
static void fq_put(void)
{
    uint8_t n = rx_frame.length;
    uint8_t h = fq_head;
    uint8_t k;
    const FW_DATA uint8_t *b = rx_frame.bytes;
    if ((uint8_t)((uint8_t)(fq_tail - h - 1u) & FQ_MASK) < (uint8_t)(n + 2u)) {
        if (hal_rx_frames_lost != 0xFFu) {
            hal_rx_frames_lost++;
        }
        return;
    }
    fq[h] = n;
    h = (uint8_t)((h + 1u) & FQ_MASK);
    fq[h] = rx_frame.checksum_ok;
    h = (uint8_t)((h + 1u) & FQ_MASK);
    for (k = 0; k < n; ++k) {
        fq[h] = b[k];
        h = (uint8_t)((h + 1u) & FQ_MASK);
    }
    if (b[0] == DC_START_ARM) {
        fq_arms_in++;
    }
    fq_head = h; /* last: the main loop sees the frame only when all of it is there */
    FQ_NOTE_HIGH();
}

/* The rest of a verdict other than DC_NEED on the candidate rx_parser.buf (the ISR's fast path
 * took the valid mirrored frames): a frame with a bad checksum, a rescan after DC_BAD. */
static void rx_resolve(uint8_t r)
{
    uint8_t k;
    if (dc_parser_resolve(&rx_parser, r, &rx_frame)) {
        if (fq_mirror && r == DC_DONE) {
            fq_commit(); /* the frame is buf[0..n-1], already in fq */
        } else {
            fq_put();
        }
        if (rx_parser.pending == 1u && rx_parser.n > 1u) {
            /* A joint frame with a bad checksum: only its first byte is consumed and the rest
             * rescanned at the next byte (dc_parser_push), which costs more than the FIFO allows
             * here. Usually no byte after the first can start a frame (dc_may_start, the
             * rescan's own test): then all are consumed now, as the rescan would. */
            for (k = 1; k < rx_parser.n; ++k) {
                if (dc_may_start(rx_parser.buf, k, rx_parser.n)) {
                    break;
                }
            }
            if (k == rx_parser.n) {
                rx_parser.pending = rx_parser.n;
            }
        }
    }
    if (r == DC_BAD) {
        fq_mirror = 0; /* rescanned: buf no longer matches fq */
    }
}

/* __shadowregs: WREG, STATUS and BSR come back from the shadow registers (RETFIE FAST) instead
 * of the software stack, 12 cycles less per interrupt. Safe here: with IPEN = 0 (reset) every
 * interrupt is this high-priority one, and SDCC emits no CALL FAST that would reuse them. */
void high_isr(void) __shadowregs __interrupt(1)
{
    /* Four sources, each a few instructions: RX bytes into the ring, TX bytes out of it, the
     * driver-enable release, the CCW counter's carry. Measured in gpsim: docs/firmware.md. */
    for (;;) {
        if (PIR1 & PIR1_RCIF) {
            /* One received byte through the frame finder. Inline: the step on a valid prefix,
             * the path of every byte of well-formed traffic; the rest (a frame's completion, a
             * rescan after a failed candidate) calls the core. */
            uint8_t i, v, r, k;
            v = RCREG;
            rx_seen = 1;
            if (rx_parser.pending != 0u && rx_parser.pending == rx_parser.n) {
                rx_parser.n = 0; /* the last frame consumed, nothing left after it */
                rx_parser.pending = 0;
            }
            if (rx_parser.pending == 0u) {
                i = rx_parser.n;
                rx_parser.buf[i] = v;
                rx_parser.n = (uint8_t)(i + 1u);
                if (i == 0u) {
                    fq_mirror = 1;
                }
                /* Room for the header, this byte and the one free slot: else copy at the end. */
                if ((uint8_t)((uint8_t)(fq_tail - fq_head - 1u) & FQ_MASK) < (uint8_t)(i + 3u)) {
                    fq_mirror = 0;
                }
                fq[(uint8_t)((uint8_t)(fq_head + 2u + i) & FQ_MASK)] = v;
#define DC_P (&rx_parser)
#include "dc_step_body.h"
#undef DC_P
                if (r != DC_NEED) {
                    if (r == DC_DONE && fq_mirror && (rx_parser.buf[0] == DC_START_ARM || rx_parser.cks_ok)) {
                        /* A valid frame (an arm packet is DONE only with its checksum), already
                         * in fq byte for byte: queue it by its header and start the next
                         * candidate afresh, as dc_parser_resolve and the consume at the next byte
                         * would (pending = n, then n = 0), without their calls: 400 cycles a
                         * frame (measured). */
                        k = rx_parser.buf[2];
                        if (rx_listen || fq_arms_in != fq_arms_out || rx_parser.buf[0] == DC_START_ARM ||
                            k == FW_JOINT_ID || k == DC_ID_BROADCAST) {
                            if (rx_parser.buf[0] == DC_START_ARM) {
                                fq_arms_in++;
                            }
                            k = fq_head;
                            fq[k] = (uint8_t)(i + 1u);
                            fq[(uint8_t)((k + 1u) & FQ_MASK)] = 1u;
                            fq_head = (uint8_t)((uint8_t)(k + 3u + i) & FQ_MASK); /* last: the frame is whole */
                            FQ_NOTE_HIGH();
                        } /* else another controller's frame, of no use to the core: dropped */
                        rx_parser.n = 0;
                        rx_parser.junk = 0;
                    } else {
                        rx_resolve(r);
                    }
                }
            } else {
                fq_mirror = 0;
                if (dc_parser_push(&rx_parser, v, &rx_frame)) {
                    fq_put();
                }
            }
        } else if (RCSTA & RCSTA_OERR) {
            /* A byte arrived with the 2-byte FIFO full; the FIFO is drained above, and the
             * receiver stays stopped until CREN is cleared and set again (datasheet 18.2.2). */
            RCSTA &= (uint8_t)~RCSTA_CREN;
            RCSTA |= RCSTA_CREN;
            if (hal_rx_overruns != 0xFFu) {
                hal_rx_overruns++;
            }
        } else {
            break;
        }
    }
    if ((PIE1 & PIE1_TXIE) && (PIR1 & PIR1_TXIF)) {
        FW_DATA fw_ring *r = tx_ring;
        uint8_t t = r->tail;
        if (r->head != t) {
            LATC |= DE_PIN; /* before the byte's start bit: TXREG goes to the shift register at once when idle */
            PIE1 &= (uint8_t)~PIE1_TMR2IE;
            TXREG = r->data[t];
            r->tail = (uint8_t)((t + 1u) & TX_MASK);
        } else {
            /* The last byte is in the shift register: watch TRMT every Timer2 period (256
             * cycles, the PWM's) and release the bus after its stop bit. */
            de_trmt_seen = 0;
            PIE1 &= (uint8_t)~PIE1_TXIE;
            PIR1 &= (uint8_t)~PIR1_TMR2IF;
            PIE1 |= PIE1_TMR2IE;
        }
    }
    if ((PIE1 & PIE1_TMR2IE) && (PIR1 & PIR1_TMR2IF)) {
        PIR1 &= (uint8_t)~PIR1_TMR2IF;
        if (!(TXSTA & TXSTA_TRMT) || (PIE1 & PIE1_TXIE)) {
            de_trmt_seen = 0;
        } else if (de_trmt_seen) {
            /* TRMT was already set one Timer2 period (256 cycles, 6 bit times) ago. TRMT rises
             * during the stop bit, so only now has the stop bit surely left the pin. */
            LATC &= (uint8_t)~DE_PIN;
            PIE1 &= (uint8_t)~PIE1_TMR2IE;
            de_trmt_seen = 0;
        } else {
            de_trmt_seen = 1;
        }
    }
    if (INTCON & INTCON_TMR0IF) {
        INTCON &= (uint8_t)~INTCON_TMR0IF;
        ccw_high++;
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

    /* Counters: the decoder board's CW pulses on T13CKI (Timer1, 16-bit), CCW pulses on T0CKI
     * (Timer0 in 8-bit mode, its overflow interrupt carries into ccw_high), rising edges. Not
     * Timer0's 16-bit mode: gpsim 0.31 counts Fosc/4 there whatever T0CS says, so that path
     * could not be tested (docs/firmware.md); the carry costs one interrupt per 256 pulses. */
    T0CON = 0xE8;             /* TMR0ON, 8-bit, T0CKI, rising edge, no prescaler */
    TMR0L = 0;
    ccw_high = 0;
    T1CON = 0x83;             /* RD16, 1:1, oscillator off, synchronised, external clock, TMR1ON */
    TMR1H = 0;
    TMR1L = 0;

    /* Tick: Timer3 free running at Fosc/4 / 8 (TICK_T3_COUNTS per ms); hal_ticks_elapsed counts
     * the ticks from its value, so none is lost to a late loop. T3CCP2:1 = 00 (CCPs on Timer1/2,
     * unused in compare mode: CCP1's PWM runs on Timer2 whatever they say). */
    T3CON = 0xB1;             /* RD16, 1:8, internal clock, TMR3ON */
    TMR3H = 0;
    TMR3L = 0;
    tick_next = TICK_T3_COUNTS;
    CCP2CON = 0x00;

    dc_parser_init(&rx_parser);
    fq_head = 0;
    fq_tail = 0;
    fq_mirror = 0;
    rx_listen = 0;
    fq_arms_in = 0;
    fq_arms_out = 0;
    rx_seen = 0;
    hal_rx_overruns = 0;
    hal_rx_frames_lost = 0;
    hal_fq_high = 0;
    PIE1 = PIE1_RCIE;
    INTCON = INTCON_GIE | INTCON_PEIE | INTCON_TMR0IE;
}

uint8_t hal_joint_id(void)
{
    return FW_JOINT_ID;
}

static uint8_t fq_next;     /* the main loop's: fq_tail after the frame handed out, until it is done */
static uint8_t fq_next_arm; /* the main loop's: 1 if the frame handed out is an arm packet */

uint8_t hal_uart_rx_frame(FW_DATA dc_frame *f, FW_DATA uint8_t *buf)
{
    uint8_t t = fq_tail;
    uint8_t n;
    uint8_t k;
    if (t == fq_head) {
        return 0;
    }
    n = fq[t];
    f->checksum_ok = fq[(uint8_t)(t + 1u)];
    t = (uint8_t)(t + 2u); /* uint8_t indices into 256 bytes: they wrap by themselves */
    f->length = n;
    fq_next = (uint8_t)(t + n);
    if ((uint16_t)t + n <= FQ_SIZE) {
        /* In place: the ISR does not write these bytes before hal_uart_rx_frame_done. Copying
         * them costs about 75 cycles a byte with SDCC, 3,000 for an arm packet. */
        f->bytes = (const FW_DATA uint8_t *)&fq[t];
    } else {
        for (k = 0; k < n; ++k) { /* the frame wraps around the end of fq */
            buf[k] = fq[t++];
        }
        f->bytes = buf;
    }
    fq_next_arm = f->bytes[0] == DC_START_ARM;
    f->kind = fq_next_arm ? (uint8_t)DC_FRAME_ARM : (uint8_t)DC_FRAME_JOINT;
    return 1;
}

void hal_uart_rx_frame_done(void)
{
    if (fq_next_arm) {
        fq_arms_out++; /* after rx_listen: the core has taken up this packet's schedule */
    }
    fq_tail = fq_next;
}

void hal_uart_rx_listen(uint8_t others)
{
    rx_listen = others;
}

uint8_t hal_uart_rx_activity(void)
{
    if (rx_seen) {
        rx_seen = 0;
        return 1;
    }
    return 0;
}

void hal_uart_tx_attach(FW_DATA fw_ring *ring)
{
    tx_ring = ring;
}

void hal_uart_tx_kick(void)
{
    PIE1 |= PIE1_TXIE; /* the ISR raises the driver enable and sends until the ring is empty */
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
    uint8_t lo;
    uint8_t hi;
    /* With interrupts off the carry cannot change under us; an overflow the ISR has not taken
     * yet shows as TMR0IF with a small TMR0L (it happened before the read). 4 cycles of latency. */
    INTCON &= (uint8_t)~INTCON_GIE;
    lo = TMR0L;
    hi = ccw_high;
    if ((INTCON & INTCON_TMR0IF) && lo < 0x80u) {
        hi++;
    }
    INTCON |= INTCON_GIE;
    return (uint16_t)(((uint16_t)hi << 8) | lo);
}

uint8_t hal_ticks_elapsed(void)
{
    uint8_t lo = TMR3L; /* RD16: reading TMR3L latches TMR3H */
    uint16_t t3 = (uint16_t)(((uint16_t)TMR3H << 8) | lo);
    uint8_t n = 0;
    while ((uint16_t)(t3 - tick_next) < 0x8000u) { /* t3 at or past tick_next, modulo the wrap */
        tick_next = (uint16_t)(tick_next + TICK_T3_COUNTS);
        n++;
    }
    return n;
}

void hal_watchdog_kick(void)
{
    __asm
        clrwdt
    __endasm;
}
