/* The parameter table speaks ASCII ("kg*m^2") so that C, Python and config files agree on it;
 * tables and figures for people show the typographic form instead. */
#include "units.h"

#include <string.h>

static const struct {
    const char *ascii, *pretty;
} replacements[] = {
    {"^2", "\xc2\xb2"},     /* ² */
    {"^3", "\xc2\xb3"},     /* ³ */
    {"^4", "\xe2\x81\xb4"}, /* ⁴ */
    {"*", "\xc2\xb7"},      /* · */
};

#define SQRT "\xe2\x88\x9a" /* √ */

/* "N^0.5" reads "√N": the root sign goes before the letters that precede "^0.5". */
static size_t insert_root(char *out, size_t used, size_t size)
{
    size_t start = used;
    while (start > 0 && ((out[start - 1] >= 'A' && out[start - 1] <= 'Z') || (out[start - 1] >= 'a' && out[start - 1] <= 'z')))
        start--;
    if (used + strlen(SQRT) + 1 > size) return used;
    memmove(out + start + strlen(SQRT), out + start, used - start);
    memcpy(out + start, SQRT, strlen(SQRT));
    return used + strlen(SQRT);
}

char *units_pretty(const char *ascii, char *out, size_t size)
{
    size_t used = 0;
    if (size == 0) return out;
    if (strcmp(ascii, "1") == 0) ascii = ""; /* dimensionless */
    while (*ascii != '\0') {
        if (strncmp(ascii, "^0.5", 4) == 0) {
            used = insert_root(out, used, size);
            ascii += 4;
            continue;
        }
        const char *piece = NULL;
        size_t consumed = 1;
        for (size_t k = 0; k < sizeof replacements / sizeof replacements[0]; k++) {
            size_t n = strlen(replacements[k].ascii);
            if (strncmp(ascii, replacements[k].ascii, n) == 0) {
                piece = replacements[k].pretty;
                consumed = n;
                break;
            }
        }
        size_t len = piece != NULL ? strlen(piece) : 1;
        if (used + len + 1 > size) break;
        memcpy(out + used, piece != NULL ? piece : ascii, len);
        used += len;
        ascii += consumed;
    }
    out[used] = '\0';
    return out;
}

size_t units_display_width(const char *utf8)
{
    size_t width = 0;
    for (const unsigned char *p = (const unsigned char *)utf8; *p != '\0'; p++)
        if ((*p & 0xC0) != 0x80) width++; /* count lead bytes, not continuation bytes */
    return width;
}
