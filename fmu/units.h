/*
 * units.h - the library's unit texts ("N*m", "kg*m^2", "m^4/(s*N^0.5)", "m^3/rev") as FMI unit
 * definitions: a name in the dotted notation tools show ("N.m", "kg.m2"), and the exponents of
 * the SI base units with the factor to them. An exponent that is not whole (N^0.5) has no
 * BaseUnit in FMI, whose exponents are integers: such a unit is declared by its name only.
 */
#ifndef DOSE_FMU_UNITS_H
#define DOSE_FMU_UNITS_H

enum { UNIT_KG, UNIT_M, UNIT_S, UNIT_A, UNIT_K, UNIT_MOL, UNIT_CD, UNIT_RAD, UNIT_N_BASE };

typedef struct fmu_unit {
    char name[64];
    int whole;                   /* every exponent is an integer: a BaseUnit can state it */
    double exponent[UNIT_N_BASE];
    double factor;               /* value in base units = factor * value in this unit */
} fmu_unit_t;

/* Read a unit text of the parameter table; 0, or -1 for a symbol it does not know. */
int fmu_unit_parse(const char *text, fmu_unit_t *u);
/* The FMI attribute name of base unit k ("kg", "m", ..., "rad"). */
const char *fmu_unit_base_name(int k);

#endif /* DOSE_FMU_UNITS_H */
