/* DC protocol frame finder and status encoder; see dc_proto.h. */
#include "dc_proto.h"

uint8_t dc_checksum(const FW_DATA uint8_t *bytes, uint8_t n)
{
    uint8_t sum = 0;
    uint8_t i;
    for (i = 0; i < n; ++i) {
        sum = (uint8_t)(sum + bytes[i]);
    }
    return (uint8_t)~sum;
}

void dc_parser_init(FW_DATA dc_parser *p)
{
    p->n = 0;
    p->pending = 0;
    p->junk = 0;
}

/* Verdict on the candidate buf[0..n-1]: */
#define DC_NEED 0u  /* a valid prefix, needs more bytes */
#define DC_BAD 1u   /* can never become a valid frame: drop buf[0] and rescan */
#define DC_DONE 2u  /* a complete frame of n bytes */

/* Arm-packet geometry as tables, not arithmetic: SDCC's pic16 port turns `% 6` and `6 * n` into
 * 16-bit library calls (about 300 cycles a byte), more than a byte time at 115200 baud. */
static const uint8_t dc_arm_len[DC_ARM_MAX_JOINTS + 1u] = {0, 10, 16, 22, 28, 34, 40}; /* 4 + 6 N */
static const uint8_t dc_is_jid[DC_FRAME_MAX] = {0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0,
                                                0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0};

/* Only the newest byte is new information, so each call checks just what it adds: O(1) per byte,
 * plus one checksum pass when the frame completes. */
static uint8_t dc_check_last(const FW_DATA uint8_t *b, uint8_t n)
{
    uint8_t i = (uint8_t)(n - 1u);
    uint8_t v = b[i];
    if (i == 0u) {
        return (v == DC_START_JOINT || v == DC_START_ARM) ? DC_NEED : DC_BAD;
    }
    if (b[0] == DC_START_JOINT) {
        if (i == 1u) {
            return v == DC_START_JOINT ? DC_NEED : DC_BAD;
        }
        if (i == 2u) {
            return v == 0xFFu ? DC_BAD : DC_NEED; /* ID 0xFF does not exist */
        }
        if (i == 3u) {
            return (v < 2u || v > DC_JOINT_LEN_MAX) ? DC_BAD : DC_NEED;
        }
        /* LEN counts INSTR, the parameters and CKS: the frame is LEN + 4 bytes. */
        return n == (uint8_t)(b[3] + 4u) ? DC_DONE : DC_NEED;
    }
    if (b[0] == DC_START_ARM) {
        uint8_t entries;
        if (i == 1u) {
            return (v == 1u || v == 2u) ? DC_NEED : DC_BAD;
        }
        if (i == 2u) {
            return (v >= 1u && v <= DC_ARM_MAX_JOINTS) ? DC_NEED : DC_BAD;
        }
        entries = b[2];
        if (n == dc_arm_len[entries]) {
            return dc_checksum(b + 1, (uint8_t)(n - 2u)) == v ? DC_DONE : DC_BAD;
        }
        if (dc_is_jid[i]) {
            /* A JID: inside this arm (1-6 or 7-12) and not named before. */
            uint8_t lo = b[1] == 1u ? 1u : 7u;
            uint8_t k;
            if (v < lo || v > (uint8_t)(lo + 5u)) {
                return DC_BAD;
            }
            for (k = 3; k < i; k = (uint8_t)(k + 6u)) {
                if (b[k] == v) {
                    return DC_BAD;
                }
            }
        }
        return DC_NEED;
    }
    return DC_BAD;
}

/* Check the whole buffer from scratch (after a shift): apply dc_check_last to each prefix and
 * stop at the first verdict. *len gets the prefix length a DONE verdict applies to. */
static uint8_t dc_check_all(const FW_DATA uint8_t *b, uint8_t n, FW_DATA uint8_t *len)
{
    uint8_t k;
    for (k = 1; k <= n; ++k) {
        uint8_t r = dc_check_last(b, k);
        if (r != DC_NEED) {
            *len = k;
            return r;
        }
    }
    *len = n;
    return DC_NEED;
}

static void dc_drop(FW_DATA dc_parser *p, uint8_t count)
{
    uint8_t k;
    for (k = count; k < p->n; ++k) {
        p->buf[k - count] = p->buf[k];
    }
    p->n = (uint8_t)(p->n - count);
}

uint8_t dc_parser_push(FW_DATA dc_parser *p, uint8_t byte, FW_DATA dc_frame *out)
{
    uint8_t r;
    uint8_t len;
    uint8_t clean = 1; /* buf[0..n-2] is known to be a valid prefix: only the new byte needs a check */
    if (p->pending) {
        /* The frame handed out last time is consumed now; bytes after it (left over from a
         * rescan) are checked again below. */
        dc_drop(p, p->pending);
        p->pending = 0;
        clean = p->n == 0u;
    }
    if (p->n == DC_FRAME_MAX) {
        dc_drop(p, 1); /* cannot happen with a valid prefix; keeps the buffer bounded anyway */
        clean = 0;
    }
    p->buf[p->n] = byte;
    p->n = (uint8_t)(p->n + 1u);
    if (clean) {
        r = dc_check_last(p->buf, p->n);
        len = p->n;
    } else {
        r = dc_check_all(p->buf, p->n, &len);
    }
    while (r == DC_BAD) {
        dc_drop(p, 1);
        if (p->junk != 0xFFu) {
            p->junk = (uint8_t)(p->junk + 1u);
        }
        if (p->n == 0u) {
            return 0;
        }
        r = dc_check_all(p->buf, p->n, &len);
    }
    if (r == DC_DONE) {
        out->kind = p->buf[0] == DC_START_ARM ? (uint8_t)DC_FRAME_ARM : (uint8_t)DC_FRAME_JOINT;
        out->checksum_ok = out->kind == DC_FRAME_ARM
                               ? 1u
                               : (uint8_t)(dc_checksum(p->buf + 2, (uint8_t)(len - 3u)) == p->buf[len - 1u]);
        out->length = len;
        out->bytes = p->buf;
        /* A joint frame whose checksum fails is still handed out (the controller answers it with
         * ERR 08), but only its first byte is consumed: a real packet may start inside it, e.g.
         * after a truncated one, and the rescan finds it as a stream decoder would. */
        p->pending = out->checksum_ok ? len : 1u;
        p->junk = 0;
        return 1;
    }
    return 0;
}

uint8_t dc_encode_status(FW_DATA uint8_t *out, uint8_t id, uint8_t err, uint8_t with_pos, uint16_t pos)
{
    uint8_t n = 5;
    out[0] = DC_START_JOINT;
    out[1] = DC_START_JOINT;
    out[2] = id;
    out[3] = with_pos ? 4u : 2u;
    out[4] = err;
    if (with_pos) {
        out[5] = (uint8_t)(pos & 0xFFu);
        out[6] = (uint8_t)(pos >> 8);
        n = 7;
    }
    out[n] = dc_checksum(out + 2, (uint8_t)(n - 2u));
    return (uint8_t)(n + 1u);
}
