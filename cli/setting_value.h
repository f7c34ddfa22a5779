/* A setting's value given to a model as design_build gives it (setting_value.c). */
#ifndef DOSESIM_SETTING_VALUE_H
#define DOSESIM_SETTING_VALUE_H

#include "dose.h"

/* Set a parameter of m from its text as a design's setting holds it: a value with a unit
 * ("20mm") converted to the parameter's SI unit, else the text to the library (a number or a
 * label). For models built again from a design's settings: a sweep's, an optimization's, the
 * peaks twin. Returns the library's code (its message in dose_last_error). */
int design_set_value(dose_model_t *m, const char *name, const char *text);

#endif
