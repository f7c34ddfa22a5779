/* Nearest names by Levenshtein distance; the table has about sixty names, so a plain O(n*m)
 * distance per name is instant. A suggestion is made only within a third of the name's length
 * (at least 2 edits), so that wild names get none rather than a misleading one. */
#include "suggest.h"

#include <string.h>

#include "dose.h"
#include "edit_distance.h"

static const char *last_part(const char *name)
{
    const char *dot = strrchr(name, '.');
    return dot != NULL ? dot + 1 : name;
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
        size_t d = edit_distance(name, info.name);
        if (strcmp(last_part(name), last_part(info.name)) == 0 && d > 1) d = 1; /* right key, wrong section */
        if (d < best_distance) best = info.name, best_distance = d;
    }
    size_t allowed = strlen(name) / 3;
    if (allowed < 2) allowed = 2;
    return best_distance <= allowed ? best : NULL;
}
