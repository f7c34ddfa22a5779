/* A design: one model with its parameters applied from a config file and the command line. */
#ifndef DOSESIM_DESIGN_H
#define DOSESIM_DESIGN_H

#include "args.h"
#include "dose.h"
#include "law_table.h"
#include "settings.h"

typedef struct design {
    char label[64];         /* "hydraulic", "cam", or the config file's name without .ini */
    const char *config;     /* the config file, or NULL */
    int drive;              /* DOSE_DRIVE_* */
    dose_model_t *model;
    settings_t settings;    /* every assignment applied, in order, with where it came from */
    law_tables_t tables;    /* cam.table, motor.table: the rows the model points into */
} design_t;

/* Build a design: drive = drive_option if >= 0, else the config file's, else hydraulic; then the
 * file's settings and the overrides, in order; then the rules across parameters. Returns
 * EXIT_DONE, or EXIT_USAGE after a message naming the file and line (or option) at fault. */
int design_build(design_t *d, const char *config, int drive_option, const override_t *overrides,
                 size_t noverrides);
/* Where a parameter's value came from ("pump.ini:12", "--set"), or NULL for its default. */
enum {
    DESIGN_STRICT = 1,          /* --strict: what would be a warning is an error (EXIT_USAGE) */
    DESIGN_SHARED_OVERRIDES = 2 /* the overrides go to several designs (compare): checked apart */
};
/* As design_build, and then the settings that the chosen drive does not use: a warning on
 * stderr for each, or under DESIGN_STRICT an error for each and EXIT_USAGE. */
int design_build_checked(design_t *d, const char *config, int drive_option, const override_t *overrides,
                         size_t noverrides, int flags);
/* For overrides shared by n designs: a warning (DESIGN_STRICT: an error, EXIT_USAGE) for each
 * that none of their drives uses. */
int design_check_shared_overrides(const design_t *designs, size_t n, const override_t *overrides,
                                  size_t noverrides, int flags);
const char *design_origin(const design_t *d, const char *name);

void design_free(design_t *d);

#endif
