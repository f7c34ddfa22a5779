/*
 * interrupt.h - the flag dose_interrupt raises and a run reads at its step boundaries.
 *
 * It is written from another thread or from a signal handler while the run reads it, so every
 * access is one atomic load or store of a lock-free int: async-signal-safe, and no data race
 * under ThreadSanitizer. The library is C99, so the atomics are the compiler's builtins where
 * it has them (GCC, Clang); elsewhere a volatile sig_atomic_t, which C99 makes safe for a signal
 * handler (though not for a second thread).
 */
#ifndef DOSE_MODEL_INTERRUPT_H
#define DOSE_MODEL_INTERRUPT_H

#include <signal.h>

#if defined(__GNUC__) && defined(__ATOMIC_RELAXED)
typedef int dose_interrupt_flag_t;
static inline void dose_interrupt_flag_store(dose_interrupt_flag_t *flag, int value)
{
    __atomic_store_n(flag, value, __ATOMIC_RELAXED);
}
static inline int dose_interrupt_flag_load(const dose_interrupt_flag_t *flag)
{
    return __atomic_load_n(flag, __ATOMIC_RELAXED);
}
#else
typedef volatile sig_atomic_t dose_interrupt_flag_t;
static inline void dose_interrupt_flag_store(dose_interrupt_flag_t *flag, int value) { *flag = value; }
static inline int dose_interrupt_flag_load(const dose_interrupt_flag_t *flag) { return *flag; }
#endif

#endif /* DOSE_MODEL_INTERRUPT_H */
