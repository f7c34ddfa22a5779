/* Tabulated laws in configs: `cam.table = FILE.csv` (the cam's lift over the turn) and
 * `motor.table = FILE.csv` (the motor's torque over its speed), read from a CSV of two columns
 * whose header names their units, and given to the library (dose_set_cam_table,
 * dose_set_motor_table; docs/dosesim.md, "Tabulated laws"). */
#ifndef DOSESIM_LAW_TABLE_H
#define DOSESIM_LAW_TABLE_H

#include <stddef.h>
#include <stdio.h>

#include "dose.h"
#include "settings.h"

typedef struct law_column_pair {
    double *x, *y; /* SI: rad and m, or rad/s and N*m */
    long *lines;   /* the file's line of each row */
    size_t n;
    char *path; /* as resolved (relative to the config file's directory) */
} law_column_pair_t;

/* The tables of a design, owned by it (the models point into them). */
typedef struct law_tables {
    law_column_pair_t cam, motor;
    double *cam_work; /* the spline's workspace of the design's own model */
} law_tables_t;

/* The setting names a table (cam.table, motor.table), not a parameter of the library. */
int law_table_is_setting(const char *name);
/* The k-th table setting's name ("cam.table"), NULL past the last: for "did you mean". */
const char *law_table_setting(int k);
/* How the library's messages name the table of a setting ("cam table" for cam.table), or NULL. */
const char *law_table_phrase(const char *name);
/* The DOSE_USED_BY_* mask of the drives a table setting applies to (cam: the drives with a cam,
 * motor: those with a motor). */
int law_table_used_by(const char *name);
/* Read the file a table setting names (relative paths from config_path's directory when the
 * setting is in a file) and give it to m, the cam's also setting cam.law = table. Returns 0, or
 * -1 after a message on stderr for each fault: "FILE:LINE: ..." for a row, the setting's place
 * for the rest. A drive without the table's part is left alone (a warning, from design.c). */
int law_tables_apply_setting(law_tables_t *t, dose_model_t *m, const setting_t *s, const char *config_path);
/* Bytes for a model and its cam table's workspace in one block (law_tables_model_in). */
size_t law_tables_model_size(const law_tables_t *t);
/* Place a model of drive in mem (law_tables_model_size bytes) and give it the tables read (a
 * spline workspace of its own after the model: models of one design run in threads side by
 * side). NULL with err set on failure. */
dose_model_t *law_tables_model_in(const law_tables_t *t, void *mem, int drive, char *err, size_t errsize);
/* The table settings of a design as config lines ("cam.table = PATH", the path made absolute:
 * the written file may live elsewhere), for --write-config and --best. */
void law_tables_write(FILE *f, const law_tables_t *t);
void law_tables_free(law_tables_t *t);

#endif
