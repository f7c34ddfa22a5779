/* By SI unit, with the few parameters whose magnitude calls for another prefix named apart:
 * moduli are GPa and the vapour pressure kPa, where MPa would read 200000 or 0.0023. */
#include "eng_units.h"

#include <string.h>

#define PI 3.14159265358979323846

static const struct {
    const char *name; /* NULL: any parameter of this unit */
    const char *si;
    eng_unit_t unit;
} table[] = {
    {"dispenser.wall_modulus", "Pa", {"GPa", 1e-9}},
    {"dispenser.liquid_modulus", "Pa", {"GPa", 1e-9}},
    {"power.wall_modulus", "Pa", {"GPa", 1e-9}},
    {"power.liquid_modulus", "Pa", {"GPa", 1e-9}},
    {"liquid.vapor_pressure", "Pa", {"kPa", 1e-3}},
    {NULL, "Pa", {"MPa", 1e-6}},
    {NULL, "m", {"mm", 1e3}},
    {NULL, "rad", {"\xc2\xb0", 180.0 / PI}},
    {NULL, "rad/s", {"rpm", 60.0 / (2.0 * PI)}},
    {NULL, "m^3", {"mL", 1e6}},
    {NULL, "m^3/rev", {"mL/rev", 1e6}},
    {NULL, "N/m", {"N/mm", 1e-3}},
    {NULL, "kg*m^2", {"kg\xc2\xb7" "cm\xc2\xb2", 1e4}},
    {NULL, "s", {"s", 1.0}},
};

eng_unit_t eng_unit_for(const char *name, const char *si_unit)
{
    for (size_t k = 0; k < sizeof table / sizeof table[0]; k++)
        if (strcmp(table[k].si, si_unit) == 0 && (table[k].name == NULL || strcmp(table[k].name, name) == 0))
            return table[k].unit;
    eng_unit_t same = {NULL, 1.0};
    return same;
}
