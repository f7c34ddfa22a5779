/* Names of the status and error codes of dose.h. */
#include "dose.h"

const char *dose_strerror(int code)
{
    switch (code) {
    case DOSE_OK: return "success";
    case DOSE_ROOT: return "stopped at a root of an event function";
    case DOSE_EINVAL: return "invalid argument";
    case DOSE_ENOMEM: return "out of memory or caller memory too small";
    case DOSE_ESTEP: return "step size underflow";
    case DOSE_EMAXSTEPS: return "maximum number of steps reached";
    case DOSE_ECALLBACK: return "a user callback failed";
    case DOSE_ENONFINITE: return "non-finite value (NaN or infinity) computed";
    case DOSE_EUNKNOWN: return "unknown name";
    case DOSE_ERANGE: return "value out of range";
    case DOSE_EINCONSISTENT: return "inconsistent parameters";
    case DOSE_ESTALL: return "cycle stalled: cycle.t_max reached";
    case DOSE_ESTATE: return "call out of order";
    case DOSE_ESINGULAR: return "singular iteration matrix";
    default: return "unknown error code";
    }
}
