/* Results as JSON for scripts: SI values under the library's names, full precision. */
#ifndef DOSESIM_JSON_H
#define DOSESIM_JSON_H

#include <stdio.h>

#include "design.h"
#include "simulate.h"
#include "warnings.h"

void json_run(FILE *f, const design_t *d, long cycles_requested, const run_result_t *r, const warnings_t *w);
/* json_run with more members after the design's: more(f, user) writes ",\n  \"key\": value..." */
void json_run_with(FILE *f, const design_t *d, long cycles_requested, const run_result_t *r, const warnings_t *w,
                   void (*more)(FILE *f, void *user), void *user);
void json_compare(FILE *f, const design_t *designs, const run_result_t *results, const warnings_t *warnings,
                  size_t n, long cycles_requested);
void json_params(FILE *f, int drive);

#endif
