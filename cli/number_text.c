#include "number_text.h"

#include <stdlib.h>

void number_text(double v, char *out, size_t size)
{
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(out, size, "%.*g", digits, v);
        if (digits == 17 || strtod(out, NULL) == v) return;
    }
}

void number_print(FILE *f, double v)
{
    char text[32];
    number_text(v, text, sizeof text);
    fputs(text, f);
}
