/* Parameter assignments with where each came from, so that errors and the report can name the
 * file and line (or the option) that set a value. */
#ifndef DOSESIM_SETTINGS_H
#define DOSESIM_SETTINGS_H

#include <stddef.h>

typedef struct setting {
    char *name;  /* dotted parameter name, e.g. "dispenser.bore" */
    char *value; /* the value as written: a number or an enumeration label */
    char *where; /* "pump.ini:12", or the option: "--set", "--rtol", "--method" */
    int in_file; /* where is FILE:LINE (messages start with it) rather than an option */
} setting_t;

typedef struct settings {
    setting_t *items;
    size_t count, capacity;
} settings_t;

/* Append a copy of the three strings. Returns 0, or -1 when out of memory. */
int settings_add(settings_t *s, const char *name, const char *value, const char *where, int in_file);
/* The last setting of name, or NULL. */
const setting_t *settings_find(const settings_t *s, const char *name);
void settings_free(settings_t *s);

#endif
