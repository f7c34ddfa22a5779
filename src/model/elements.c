/* The elements of the dosing system: motor, valves, compliant chambers. */
#include "model/elements.h"

#include <math.h>

double motor_kloss(double omega_m, double sync_speed, double breakdown_torque, double critical_slip)
{
    double slip = (sync_speed - omega_m) / sync_speed;
    return 2.0 * breakdown_torque * slip * critical_slip / (slip * slip + critical_slip * critical_slip);
}

double valve_flow(double conductance, double dp, double transition_pressure)
{
    if (!(dp > 0.0)) return 0.0;
    if (transition_pressure > 0.0)
        return conductance * dp / sqrt(sqrt(dp * dp + transition_pressure * transition_pressure));
    return conductance * sqrt(dp);
}

double orifice_flow(double conductance, double dp)
{
    return dp >= 0.0 ? conductance * sqrt(dp) : -conductance * sqrt(-dp);
}

double effective_compressibility(double bore, double wall_thickness, double wall_modulus,
                                 double liquid_modulus)
{
    return (1.0 + bore * liquid_modulus / (wall_thickness * wall_modulus)) / liquid_modulus;
}
