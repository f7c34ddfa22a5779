/* The units a designer reads a parameter in (mm, MPa, rpm, °, mL, ...) for the library's SI
 * unit of it: the report's parameter table shows both. */
#ifndef DOSESIM_ENG_UNITS_H
#define DOSESIM_ENG_UNITS_H

typedef struct eng_unit {
    const char *symbol; /* UTF-8, "" for a plain number */
    double scale;       /* engineering value = SI value * scale */
} eng_unit_t;

/* The engineering unit of parameter name whose SI unit is si_unit (the library's ASCII form);
 * the SI unit itself (scale 1) when there is no better one. */
eng_unit_t eng_unit_for(const char *name, const char *si_unit);

#endif
