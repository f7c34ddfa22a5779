/* Reading a tabulated law (law_table.h). The file:
 *
 *     # lift measured with a dial gauge, 5 degree steps     (comments and blank lines skipped)
 *     angle [deg], lift [mm]                                (the header: two columns, units)
 *     0, 0.000
 *     5, 0.034
 *     ...
 *
 * The units are read with the command line's unit table (quantity.c) and checked against what
 * the column is: an angle, a length, a speed, a torque. Every bad line is reported, each at its
 * FILE:LINE; the library's rules on the rows (angles increasing, the turn closed, one rise and
 * one return) name a row, which is put back on its line. */
#include "law_table.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "diag.h"
#include "quantity.h"

typedef struct law_kind {
    const char *setting;             /* "cam.table" */
    const char *what;                /* "cam table": how the library's messages begin */
    const char *column[2], *unit[2]; /* what each column is, its SI unit */
    const char *example;             /* a header line */
    int reports;                     /* DOSE_REPORTS_* the drive needs */
} law_kind_t;

static const law_kind_t law_kinds[] = {
    {"cam.table", "cam table", {"angle", "lift"}, {"rad", "m"}, "angle [deg], lift [mm]", DOSE_REPORTS_CAM},
    {"motor.table",
     "motor table",
     {"speed", "torque"},
     {"rad/s", "N*m"},
     "speed [rpm], torque [N*m]",
     DOSE_REPORTS_SHAFT},
};

static const law_kind_t *law_kind_of(const char *name)
{
    for (size_t k = 0; k < sizeof law_kinds / sizeof law_kinds[0]; k++)
        if (strcmp(name, law_kinds[k].setting) == 0) return &law_kinds[k];
    return NULL;
}

int law_table_is_setting(const char *name) { return law_kind_of(name) != NULL; }

const char *law_table_setting(int k)
{
    return k >= 0 && (size_t)k < sizeof law_kinds / sizeof law_kinds[0] ? law_kinds[k].setting : NULL;
}

const char *law_table_phrase(const char *name)
{
    const law_kind_t *kind = law_kind_of(name);
    return kind != NULL ? kind->what : NULL;
}

int law_table_used_by(const char *name)
{
    const law_kind_t *kind = law_kind_of(name);
    int mask = 0;
    for (int drive = 0; kind != NULL && drive < dose_drive_count(); drive++) {
        dose_drive_info_t info = {sizeof info, NULL, NULL, 0};
        if (dose_drive_info(drive, &info) == DOSE_OK && (info.reports & kind->reports)) mask |= 1 << drive;
    }
    return mask;
}

static char *law_trim(char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n')) s[--n] = '\0';
    return s;
}

/* The two fields of a line, split at its one comma; 0, or -1 if it has not two. */
static int law_split(char *line, char **a, char **b)
{
    char *comma = strchr(line, ',');
    if (comma == NULL || strchr(comma + 1, ',') != NULL) return -1;
    *comma = '\0';
    *a = law_trim(line), *b = law_trim(comma + 1);
    return 0;
}

/* The factor to SI of a header field "NAME [UNIT]" (or "NAME (UNIT)"); 0, or -1 after a message. */
static int law_header_unit(const law_kind_t *kind, int column, char *field, const char *path, long line, double *factor)
{
    char *open = strpbrk(field, "[("), *close = open != NULL ? strchr(open, *open == '[' ? ']' : ')') : NULL;
    if (open == NULL || close == NULL || law_trim(close + 1)[0] != '\0') {
        diag_located("%s:%ld: column %d '%s': the header names each column with its unit, e.g. '%s'", path, line,
                     column + 1, field, kind->example);
        return -1;
    }
    *close = '\0';
    char text[96], why[300];
    snprintf(text, sizeof text, "1 %s", law_trim(open + 1));
    if (quantity_read(text, kind->unit[column], factor, why, sizeof why) != QUANTITY_CONVERTED) {
        diag_located("%s:%ld: column %d (the %s): unit '%s': %s", path, line, column + 1, kind->column[column],
                     law_trim(open + 1), *law_trim(open + 1) ? why : "empty");
        return -1;
    }
    return 0;
}

static int law_number(const char *text, double *value)
{
    char *end;
    errno = 0;
    *value = strtod(text, &end);
    return end != text && *end == '\0' && errno != ERANGE ? 0 : -1;
}

static int law_append(law_column_pair_t *c, size_t *cap, double x, double y, long line)
{
    if (c->n == *cap) {
        size_t grown = *cap ? 2 * *cap : 64;
        double *nx = realloc(c->x, grown * sizeof *nx);
        if (nx != NULL) c->x = nx;
        double *ny = realloc(c->y, grown * sizeof *ny);
        if (ny != NULL) c->y = ny;
        long *nl = realloc(c->lines, grown * sizeof *nl);
        if (nl != NULL) c->lines = nl;
        if (nx == NULL || ny == NULL || nl == NULL) return -1;
        *cap = grown;
    }
    c->x[c->n] = x, c->y[c->n] = y, c->lines[c->n] = line;
    c->n++;
    return 0;
}

static void law_columns_free(law_column_pair_t *c)
{
    free(c->x), free(c->y), free(c->lines), free(c->path);
    memset(c, 0, sizeof *c);
}

/* A message at the setting's place: "FILE:LINE: cam.table = X: ..." or "dosesim: --set: ...". */
static void law_report_at_setting(const setting_t *s, const char *message)
{
    if (s->in_file)
        diag_located("%s: %s = %s: %s", s->where, s->name, s->value, message);
    else
        diag_error("%s: %s = %s: %s", s->where, s->name, s->value, message);
}

/* Read path into c (SI values); 0, or -1 after a message for each bad line. */
static int law_read(const law_kind_t *kind, const char *path, law_column_pair_t *c, const setting_t *s)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        char message[1200];
        snprintf(message, sizeof message, "cannot read '%s': %s", path, strerror(errno));
        law_report_at_setting(s, message);
        return -1;
    }
    char *buf = NULL;
    size_t bufcap = 0, cap = 0;
    long line = 0;
    int failed = 0, have_header = 0;
    double factor[2] = {1.0, 1.0};
    ssize_t len;
    while ((len = getline(&buf, &bufcap, f)) >= 0) {
        line++;
        if (strlen(buf) != (size_t)len) {
            diag_located("%s:%ld: a NUL byte in the line (not a CSV file?)", path, line);
            failed = 1;
            continue;
        }
        char *text = law_trim(line == 1 && strncmp(buf, "\xef\xbb\xbf", 3) == 0 ? buf + 3 : buf);
        if (*text == '\0' || *text == '#') continue;
        char *a, *b;
        if (law_split(text, &a, &b) != 0) {
            diag_located("%s:%ld: expected two values separated by a comma (%s, %s)", path, line, kind->column[0],
                         kind->column[1]);
            failed = 1;
            if (!have_header) have_header = -1; /* the header is this line: no units to convert by */
            continue;
        }
        if (!have_header) {
            have_header = 1;
            if (law_header_unit(kind, 0, a, path, line, &factor[0]) != 0) failed = 1;
            if (law_header_unit(kind, 1, b, path, line, &factor[1]) != 0) failed = 1;
            continue;
        }
        double x, y;
        int bad_x = law_number(a, &x) != 0, bad_y = law_number(b, &y) != 0;
        if (bad_x || bad_y) {
            diag_located("%s:%ld: %s '%s' is not a number", path, line, kind->column[bad_x ? 0 : 1], bad_x ? a : b);
            failed = 1;
            continue;
        }
        if (law_append(c, &cap, x * factor[0], y * factor[1], line) != 0) {
            diag_error("out of memory reading '%s'", path);
            failed = 1;
            break;
        }
    }
    if (!feof(f) && !failed) {
        diag_error("cannot read '%s': %s", path, strerror(errno != 0 ? errno : EIO));
        failed = 1;
    }
    free(buf);
    fclose(f);
    if (!failed && have_header == 0) {
        diag_located("%s:%ld: no header line: the file begins with '%s'", path, line > 0 ? line : 1, kind->example);
        failed = 1;
    }
    return failed ? -1 : 0;
}

/* path as the setting means it: a relative path in a config file is relative to its directory. */
static char *law_resolve(const setting_t *s, const char *config_path)
{
    const char *slash = s->in_file && config_path != NULL && s->value[0] != '/' ? strrchr(config_path, '/') : NULL;
    size_t dir = slash != NULL ? (size_t)(slash - config_path) + 1 : 0;
    char *out = malloc(dir + strlen(s->value) + 1);
    if (out == NULL) return NULL;
    memcpy(out, config_path != NULL ? config_path : "", dir);
    strcpy(out + dir, s->value);
    return out;
}

/* The library's message about the rows: on the row's line when it names one ("cam table row 7"). */
static void law_report(const law_kind_t *kind, const law_column_pair_t *c, const setting_t *s, const char *message)
{
    char prefix[48];
    snprintf(prefix, sizeof prefix, "%s row ", kind->what);
    if (strncmp(message, prefix, strlen(prefix)) == 0) {
        unsigned long row = strtoul(message + strlen(prefix), NULL, 10);
        if (row >= 1 && row <= c->n) {
            diag_located("%s:%ld: %s", c->path, c->lines[row - 1], message);
            return;
        }
    }
    law_report_at_setting(s, message);
}

/* Give the rows to m (the cam's with its own workspace). */
static int law_give(const law_tables_t *t, const law_kind_t *kind, dose_model_t *m, double *work)
{
    if (kind == &law_kinds[0]) {
        size_t need = dose_cam_table_work_size(t->cam.n);
        int rc = dose_set_cam_table(m, t->cam.x, t->cam.y, t->cam.n, work, need);
        return rc != DOSE_OK ? rc : dose_set_string(m, "cam.law", "table");
    }
    return dose_set_motor_table(m, t->motor.x, t->motor.y, t->motor.n);
}

static int law_drive_has(const dose_model_t *m, const law_kind_t *kind)
{
    return (law_table_used_by(kind->setting) >> dose_model_drive(m)) & 1;
}

int law_tables_apply_setting(law_tables_t *t, dose_model_t *m, const setting_t *s, const char *config_path)
{
    const law_kind_t *kind = law_kind_of(s->name);
    if (!law_drive_has(m, kind)) return 0; /* the unused-settings check warns */
    law_column_pair_t read;
    memset(&read, 0, sizeof read);
    read.path = law_resolve(s, config_path);
    if (read.path == NULL || law_read(kind, read.path, &read, s) != 0) {
        if (read.path == NULL) diag_error("out of memory");
        law_columns_free(&read);
        return -1;
    }
    double *work = NULL;
    if (kind == &law_kinds[0]) {
        size_t need = dose_cam_table_work_size(read.n);
        work = need > 0 ? malloc(need * sizeof *work) : NULL;
        if (need > 0 && work == NULL) {
            diag_error("out of memory");
            law_columns_free(&read);
            return -1;
        }
    }
    law_tables_t trial = *t; /* the design's tables change only once m has taken the new one */
    if (kind == &law_kinds[0])
        trial.cam = read;
    else
        trial.motor = read;
    int rc = law_give(&trial, kind, m, work);
    if (rc != DOSE_OK) {
        law_report(kind, &read, s, dose_last_error(m));
        free(work);
        law_columns_free(&read);
        return -1;
    }
    /* in use: the design keeps it (and frees a table it replaced, which m no longer reads) */
    if (kind == &law_kinds[0]) {
        law_columns_free(&t->cam);
        free(t->cam_work);
        t->cam = read, t->cam_work = work;
    } else {
        law_columns_free(&t->motor);
        t->motor = read;
    }
    return 0;
}

static size_t law_align(size_t n) { return (n + 15u) & ~(size_t)15u; }

size_t law_tables_model_size(const law_tables_t *t)
{
    return law_align(dose_model_size()) + dose_cam_table_work_size(t->cam.n) * sizeof(double);
}

dose_model_t *law_tables_model_in(const law_tables_t *t, void *mem, int drive, char *err, size_t errsize)
{
    dose_model_t *m = dose_model_init_in(mem, dose_model_size(), drive);
    if (m == NULL) {
        snprintf(err, errsize, "cannot place a model");
        return NULL;
    }
    double *work = (double *)(void *)((char *)mem + law_align(dose_model_size()));
    for (size_t k = 0; k < sizeof law_kinds / sizeof law_kinds[0]; k++) {
        const law_column_pair_t *c = k == 0 ? &t->cam : &t->motor;
        if (c->n == 0 || !law_drive_has(m, &law_kinds[k])) continue;
        if (law_give(t, &law_kinds[k], m, work) != DOSE_OK) {
            snprintf(err, errsize, "%s: %s", c->path, dose_last_error(m));
            return NULL;
        }
    }
    return m;
}

void law_tables_write(FILE *f, const law_tables_t *t)
{
    for (size_t k = 0; k < sizeof law_kinds / sizeof law_kinds[0]; k++) {
        const law_column_pair_t *c = k == 0 ? &t->cam : &t->motor;
        if (c->n == 0) continue;
        char cwd[4096];
        int relative = c->path[0] != '/' && getcwd(cwd, sizeof cwd) != NULL;
        fprintf(f, "%s%s = %s%s%s\n", k == 0 || t->cam.n == 0 ? "\n# the measured curves (tabulated laws)\n" : "",
                law_kinds[k].setting, relative ? cwd : "", relative ? "/" : "", c->path);
    }
}

void law_tables_free(law_tables_t *t)
{
    law_columns_free(&t->cam);
    law_columns_free(&t->motor);
    free(t->cam_work);
    t->cam_work = NULL;
}
