/* libFuzzer target: dosesim's INI reader (cli/config.c) on arbitrary bytes, then every setting
 * it accepted applied to a model of the drive it chose, as dosesim does (cli/design.c).
 * Checked besides the sanitizers: the reader succeeds or fails with its one message, every
 * setting it returns has a parameter-shaped name, a value without a line break and a
 * "fuzz.ini:LINE" origin, and the drive is one of the two. */
#include <ctype.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config.h"
#include "diag.h"
#include "dose.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_setting(const setting_t *s)
{
    if (s->name[0] == '\0' || strchr(s->value, '\n') != NULL || strncmp(s->where, "fuzz.ini:", 9) != 0) abort();
    for (const char *p = s->name; *p != '\0'; p++)
        if (!(isalnum((unsigned char)*p) || *p == '_' || *p == '.')) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* fmemopen of zero bytes is refused by some C libraries: one spare byte, not read. */
    char *copy = malloc(size + 1);
    if (copy == NULL) return 0;
    memcpy(copy, data, size);
    FILE *f = fmemopen(copy, size > 0 ? size : 1, "r");
    if (f == NULL) abort();
    if (size == 0) fgetc(f);
    settings_t settings = {NULL, 0, 0};
    int drive = -1;
    int rc = config_parse(f, "fuzz.ini", &settings, &drive);
    if (rc != EXIT_DONE && rc != EXIT_USAGE) abort();
    if (drive != -1 && drive != DOSE_DRIVE_CAM && drive != DOSE_DRIVE_HYDRAULIC) abort();
    if (rc == EXIT_DONE) {
        dose_model_t *m = dose_model_new(drive >= 0 ? drive : DOSE_DRIVE_HYDRAULIC);
        if (m == NULL) abort();
        for (size_t k = 0; k < settings.count; k++) {
            check_setting(&settings.items[k]);
            dose_set_string(m, settings.items[k].name, settings.items[k].value);
        }
        dose_validate(m);
        dose_model_free(m);
    }
    settings_free(&settings);
    fclose(f);
    free(copy);
    return 0;
}
