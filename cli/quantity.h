/* Values typed with their unit ("8 MPa", "20mm", "1500rpm", "30deg", "2 mL", "90%"), converted to
 * the SI unit of the parameter they are given for, with the dimension checked: a pressure given
 * for a bore is an error naming both, not a silent 8e6 m. */
#ifndef DOSESIM_QUANTITY_H
#define DOSESIM_QUANTITY_H

#include <stddef.h>

typedef enum {
    QUANTITY_PLAIN,     /* a number with no unit: the text is left to the library as it is */
    QUANTITY_CONVERTED, /* a number and a unit: *value holds it in the parameter's unit */
    QUANTITY_NOT_A_NUMBER, /* no number in front: a label ("poly7") or a typo, for the library */
    QUANTITY_ERROR      /* a number with an unknown unit, or one of the wrong dimension: *why */
} quantity_kind_t;

/* Read text as a value for a parameter whose SI unit is param_unit (the library's ASCII form,
 * e.g. "m^4/(s*N^0.5)"; "1" or "" for a dimensionless one). */
quantity_kind_t quantity_read(const char *text, const char *param_unit, double *value, char *why, size_t why_size);

/* The unit symbols understood, for help texts: "m, g, s, min, h, ...". */
const char *quantity_symbols(void);

#endif
