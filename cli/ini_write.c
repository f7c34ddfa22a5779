/* Parameters are grouped by the first part of their name, one [section] each, in the order of
 * the library's table; a name with more than one dot goes before the sections, whole, because
 * the reader takes a key with a dot as a full name. */
#include "ini_write.h"

#include <string.h>

#include "drive.h"

static void write_value(FILE *f, const dose_model_t *m, const dose_param_info_t *p)
{
    double v = 0.0;
    dose_get(m, p->name, &v);
    int kind = p->flags & DOSE_PARAM_KIND_MASK;
    if (kind == DOSE_PARAM_ENUM && v >= 0.0 && (int)v < p->nlabels)
        fputs(p->labels[(int)v], f);
    else
        fprintf(f, "%.17g", v);
}

static void write_comment(FILE *f, const char *comment)
{
    for (const char *line = comment; line != NULL && *line != '\0';) {
        const char *end = strchr(line, '\n');
        size_t len = end != NULL ? (size_t)(end - line) : strlen(line);
        fprintf(f, "# %.*s\n", (int)len, line);
        line = end != NULL ? end + 1 : line + len;
    }
}

void ini_write_design(FILE *f, const dose_model_t *m, const char *comment)
{
    int drive = dose_model_drive(m);
    write_comment(f, comment);
    fprintf(f, "drive = %s\n", drive_name(drive));
    int n = dose_param_count();
    dose_param_info_t p;
    for (int i = 0; i < n; i++) { /* names with no dot or with two or more, whole */
        const char *dot = NULL;
        if (drive_param_info(i, drive, &p) && ((dot = strchr(p.name, '.')) == NULL || strchr(dot + 1, '.') != NULL)) {
            fprintf(f, "%s = ", p.name);
            write_value(f, m, &p);
            fputc('\n', f);
        }
    }
    for (int i = 0; i < n; i++) {
        if (!drive_param_info(i, drive, &p)) continue;
        const char *dot = strchr(p.name, '.');
        if (dot == NULL || strchr(dot + 1, '.') != NULL) continue;
        size_t len = (size_t)(dot - p.name);
        int seen = 0; /* this section was written with an earlier parameter */
        for (int j = 0; j < i && !seen; j++) {
            dose_param_info_t q;
            if (drive_param_info(j, drive, &q) && strncmp(q.name, p.name, len) == 0 && q.name[len] == '.' &&
                strchr(q.name + len + 1, '.') == NULL)
                seen = 1;
        }
        if (seen) continue;
        fprintf(f, "\n[%.*s]\n", (int)len, p.name);
        for (int j = i; j < n; j++) {
            dose_param_info_t q;
            if (!drive_param_info(j, drive, &q) || strncmp(q.name, p.name, len) != 0 || q.name[len] != '.' ||
                strchr(q.name + len + 1, '.') != NULL)
                continue;
            fprintf(f, "%s = ", q.name + len + 1);
            write_value(f, m, &q);
            fputc('\n', f);
        }
    }
}
