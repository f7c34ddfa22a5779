/* Names of the status and error codes of dose.h, from the one list there. */
#include "dose.h"

#define DOSE_STATUS_CASE_(name, value, text) \
    case name: return text;

const char *dose_strerror(int code)
{
    switch (code) {
        DOSE_STATUS_CODES(DOSE_STATUS_CASE_)
    default: return "unknown error code";
    }
}
