/* Nearest names by Levenshtein distance; the table has about sixty names, so a plain O(n*m)
 * distance per name is instant. A suggestion is made only within a third of the name's length
 * (at least 2 edits), so that wild names get none rather than a misleading one. */
#include "suggest.h"

#include <string.h>

#include "dose.h"
#include "edit_distance.h"
#include "law_table.h"

static const char *last_part(const char *name)
{
    const char *dot = strrchr(name, '.');
    return dot != NULL ? dot + 1 : name;
}

/* Distances in half edits: the right key under the wrong section counts one and a half, so
 * that a name one true edit away ("moter.table": motor.table) wins over another section's key
 * (cam.table), and a wholly other name further away loses to it. */
static void consider(const char *name, const char *known, const char **best, size_t *best_distance)
{
    size_t d = edit_distance(name, known);
    d = d == (size_t)-1 ? d : 2 * d;
    if (strcmp(last_part(name), last_part(known)) == 0 && d > 3) d = 3; /* right key, wrong section */
    if (d < *best_distance) *best = known, *best_distance = d;
}

const char *suggest_parameter(const char *name)
{
    if (name == NULL || *name == '\0') return NULL;
    const char *best = NULL;
    size_t best_distance = (size_t)-1;
    for (int k = 0; k < dose_param_count(); k++) {
        dose_param_info_t info;
        memset(&info, 0, sizeof info);
        info.size = sizeof info;
        if (dose_param_info(k, &info) != DOSE_OK) continue;
        consider(name, info.name, &best, &best_distance);
    }
    for (int k = 0; law_table_setting(k) != NULL; k++) /* the command line's own: cam.table, motor.table */
        consider(name, law_table_setting(k), &best, &best_distance);
    size_t allowed = strlen(name) / 3;
    if (allowed < 2) allowed = 2;
    return best_distance <= 2 * allowed ? best : NULL;
}
