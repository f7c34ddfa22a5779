/* --vary NAME=LO:HI[:log] of optimize: a continuous parameter and the interval it is searched in. */
#ifndef DOSESIM_VARY_RANGE_H
#define DOSESIM_VARY_RANGE_H

#include <stddef.h>

typedef struct vary_range {
    char name[128];  /* the parameter's dotted name */
    double lo, hi;   /* lo < hi, inside the parameter's bounds */
    int log;         /* searched on a logarithmic scale (lo > 0) */
} vary_range_t;

/* Parse text for drive. Says what is wrong on stderr and returns -1 on an error. */
int vary_range_parse(const char *text, int drive, vary_range_t *out);
/* The parameter's value at u in [0, 1] of the interval (linear, or geometric with log). */
double vary_range_at(const vary_range_t *r, double u);

#endif
