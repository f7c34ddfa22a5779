/* A config file is named with its number of settings (the report's parameter table lists each
 * with its line); every setting from the command line is listed, in the order applied. */
#include "design_text.h"

#include <string.h>

#include "drive.h"
#include "escape.h"

void design_title(const design_t *d, char *out, size_t size)
{
    const char *drive = drive_name(d->drive);
    if (d->config == NULL || strcmp(d->label, drive) == 0)
        snprintf(out, size, "Dosing system, %s drive", drive);
    else
        snprintf(out, size, "Dosing system %s, %s drive", d->label, drive);
}

void design_describe_xml(FILE *f, const design_t *d)
{
    size_t from_file = 0, from_options = 0;
    for (size_t k = 0; k < d->settings.count; k++) {
        if (d->settings.items[k].in_file)
            from_file++;
        else
            from_options++;
    }
    fputs("design: ", f);
    if (d->config != NULL) {
        escape_xml(f, d->config);
        fprintf(f, " (%zu setting%s)", from_file, from_file == 1 ? "" : "s");
    } else {
        fprintf(f, "the built-in defaults of the %s drive", drive_name(d->drive));
    }
    if (from_options == 0) return;
    fputs(", then ", f);
    size_t listed = 0;
    for (size_t k = 0; k < d->settings.count; k++) {
        const setting_t *s = &d->settings.items[k];
        if (s->in_file) continue;
        if (listed++) fputs(", ", f);
        escape_xml(f, s->name);
        fputs(" = ", f);
        escape_xml(f, s->value);
        fputs(" (", f);
        escape_xml(f, s->where);
        fputc(')', f);
    }
}
