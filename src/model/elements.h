/* The elements of the dosing system (docs/model.md section 3, "Elements"): pure functions of their inputs. */
#ifndef DOSE_MODEL_ELEMENTS_H
#define DOSE_MODEL_ELEMENTS_H

/* Kloss characteristic: motor torque at motor speed omega_m. Written with the slip in the numerator
 * so that s = 0 (synchronous speed) needs no special case. */
double dose_motor_kloss(double omega_m, double sync_speed, double breakdown_torque, double critical_slip);

/* Check-valve flow for the pressure drop dp across it: G*sqrt(dp) for dp > 0, else 0; with a
 * transition pressure delta > 0 the root is regularized as G*dp/(dp^2 + delta^2)^(1/4). */
double dose_valve_flow(double conductance, double dp, double transition_pressure);

/* Flow through a path of conductance G in both directions: G*sign(dp)*sqrt(|dp|). */
double dose_orifice_flow(double conductance, double dp);

/* Effective compressibility of a liquid in an elastic cylinder, 1/Pa. */
double dose_effective_compressibility(double bore, double wall_thickness, double wall_modulus,
                                 double liquid_modulus);

#endif
