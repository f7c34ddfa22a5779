/* constants.h - the mathematical constants of the library, defined once. */
#ifndef DOSE_CONSTANTS_H
#define DOSE_CONSTANTS_H

#define DOSE_PI 3.14159265358979323846
#define DOSE_TWO_PI 6.28318530717958647692 /* one revolution, rad */

#endif /* DOSE_CONSTANTS_H */
