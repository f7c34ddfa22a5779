/* A growable list of assignments; tens of entries, so lookups are linear. */
#include "settings.h"

#include <stdlib.h>
#include <string.h>

int settings_add(settings_t *s, const char *name, const char *value, const char *where, int in_file)
{
    if (s->count == s->capacity) {
        size_t capacity = s->capacity ? 2 * s->capacity : 16;
        setting_t *items = realloc(s->items, capacity * sizeof *items);
        if (items == NULL) return -1;
        s->items = items, s->capacity = capacity;
    }
    setting_t *e = &s->items[s->count];
    e->name = strdup(name);
    e->value = strdup(value);
    e->where = strdup(where);
    e->in_file = in_file;
    if (e->name == NULL || e->value == NULL || e->where == NULL) {
        free(e->name), free(e->value), free(e->where);
        return -1;
    }
    s->count++;
    return 0;
}

const setting_t *settings_find(const settings_t *s, const char *name)
{
    for (size_t k = s->count; k-- > 0;)
        if (strcmp(s->items[k].name, name) == 0) return &s->items[k];
    return NULL;
}

void settings_free(settings_t *s)
{
    for (size_t k = 0; k < s->count; k++) free(s->items[k].name), free(s->items[k].value), free(s->items[k].where);
    free(s->items);
    s->items = NULL;
    s->count = s->capacity = 0;
}
