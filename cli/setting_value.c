/* A design's settings hold values as written ("20mm", "poly7"); design_build converts a value
 * with a unit before it sets it, and so must every model built again from those settings, or a
 * config with "stroke = 20mm" runs in `dosesim run` and is invalid in every design of a sweep. */
#include "setting_value.h"

#include <string.h>

#include "quantity.h"

int design_set_value(dose_model_t *m, const char *name, const char *text)
{
    int index = dose_param_find(name);
    dose_param_info_t info;
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    double value = 0.0;
    char why[400];
    if (index >= 0 && dose_param_info(index, &info) == DOSE_OK &&
        quantity_read(text, info.unit, &value, why, sizeof why) == QUANTITY_CONVERTED)
        return dose_set(m, name, value);
    return dose_set_string(m, name, text);
}
